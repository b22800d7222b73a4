use lambert::math::Vec3;
use lambert::raster::visibility::bsp::*;
#[test]
fn scratch() {
    for level in 2..=7 {
        let m = lambert::testing::displaced_icosphere(level);
        let t: Vec<[Vec3; 3]> = m.indices.iter().map(|i| i.map(|k| m.positions[k as usize])).collect();
        for choice in [PartitionChoice::LeastCrossing, PartitionChoice::FirstPolygon] {
            if choice == PartitionChoice::FirstPolygon && level > 5 {
                continue;
            }
            let t0 = std::time::Instant::now();
            let tree = BspTree::build(&t, &BspSettings { choice, ..Default::default() });
            println!("level {level} {choice:?} tris {} {:?} {:.3}s", t.len(), tree.stats(), t0.elapsed().as_secs_f64());
        }
    }
}
