//! The painter's sort keys and drawing order: one depth per triangle from its three vertex
//! depths (minimum, maximum or centroid), triangles sorted farthest first, stably.

crate::names::named_enum! {
    /// The depth that sorts a triangle in the painter's algorithm (setting `painter_key`).
    #[derive(Default)]
    pub enum PainterKey: "painter key" {
        /// The nearest vertex's depth (the notes' "minimum depth").
        #[default]
        Min = "min",
        /// The farthest vertex's depth.
        Max = "max",
        /// The mean of the three vertex depths.
        Centroid = "centroid",
    }
}

impl PainterKey {
    /// The key of a triangle with vertex depths `d`.
    pub fn of(self, d: [f32; 3]) -> f32 {
        match self {
            PainterKey::Min => d[0].min(d[1]).min(d[2]),
            PainterKey::Max => d[0].max(d[1]).max(d[2]),
            PainterKey::Centroid => (d[0] + d[1] + d[2]) / 3.0,
        }
    }
}

/// Triangle order, farthest first, by the key of eye-space depth d = −z_eye of the vertices
/// (the notes: "sort by minimum depth"); stable (ties keep submission order). A NaN key sorts
/// as farther than everything (`f32::total_cmp`), so such triangles are drawn first.
pub fn painter_order(depths: &[[f32; 3]], key: PainterKey) -> Vec<u32> {
    let keys: Vec<f32> = depths.iter().map(|d| key.of(*d)).collect();
    let mut order: Vec<u32> = (0..depths.len() as u32).collect();
    order.sort_by(|&a, &b| keys[b as usize].total_cmp(&keys[a as usize]));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_stable_farthest_first_order() {
        let d = [[1.0, 5.0, 3.0], [2.0, 2.0, 2.0], [0.5, 9.0, 0.5], [2.0, 2.0, 2.0]];
        assert_eq!(PainterKey::Min.of(d[0]), 1.0);
        assert_eq!(PainterKey::Max.of(d[0]), 5.0);
        assert_eq!(PainterKey::Centroid.of(d[0]), 3.0);
        // Min keys 1, 2, 0.5, 2: farthest first, the tie 1/3 in submission order.
        assert_eq!(painter_order(&d, PainterKey::Min), vec![1, 3, 0, 2]);
        // Max keys 5, 2, 9, 2.
        assert_eq!(painter_order(&d, PainterKey::Max), vec![2, 0, 1, 3]);
        // Centroid keys 3, 2, 3.33, 2.
        assert_eq!(painter_order(&d, PainterKey::Centroid), vec![2, 0, 1, 3]);
        assert!(painter_order(&[], PainterKey::Min).is_empty());
    }
}
