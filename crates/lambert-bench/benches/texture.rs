//! Criterion benches of the texture filters (issue 10): lookups of a 1024² RGBA8 sRGB
//! texture (noise, so no cache favours one filter) at 4,096 random positions, through every
//! filter, with a footprint of about 4 × 1.5 texels (a minified, anisotropic pixel), and the
//! structures' builds.
//!
//! - `texture/lookup/{nearest,bilinear,mip,trilinear,sat,anisotropic}`: a batch of 4,096
//!   lookups at random positions each (criterion reports lookups per second).
//! - `texture/coherent/<filter>`: a batch of 4,096 lookups along 64 rows of 64 neighbouring
//!   pixels, as a rasterizer's tile asks for them (the same footprint; caches help).
//! - `texture/lanes/<filter>`: the coherent tile's 4,096 lookups eight at a time
//!   (`Source::sample8`, what the rasterizer's fragment batches call).
//! - `texture/single/<filter>`: one lookup per iteration (the latency of one).
//! - `texture/build/{mip,sat}`: the MIP pyramid and the summed-area table of the texture.
//!
//! Run: `cargo bench -p lambert-bench --bench texture`.

use criterion::{Criterion, Throughput};
use lambert::math::lanes::{V2x8, LANES};
use lambert::texture::batch::Footprint8;
use lambert::texture::filter::{Footprint, Source};
use lambert::texture::mip::MipChain;
use lambert::texture::sat::SummedAreaTable;
use lambert::texture::{TexelData, Texels, TextureFilter, WrapMode};
use lambert::{Rng, Vec2};
use std::sync::Arc;
use std::time::Duration;

const SIZE: u32 = 1024;
const LOOKUPS: usize = 4096;

fn texture() -> Arc<Texels> {
    let mut r = Rng::new(&[7, 1]);
    let data = (0..SIZE * SIZE).map(|_| std::array::from_fn(|_| (r.next_u32() >> 24) as u8)).collect();
    Arc::new(Texels::new(SIZE, SIZE, true, TexelData::Rgba8(data)).expect("a valid texture"))
}

fn benches(c: &mut Criterion) {
    let t = texture();
    let (mips, sat) = (MipChain::build(Arc::clone(&t)), SummedAreaTable::build(&t));
    let source = Source { base: &t, wrap: (WrapMode::Repeat, WrapMode::Repeat), mips: Some(&mips), sat: Some(&sat) };
    let mut r = Rng::new(&[7, 2]);
    let uvs: Vec<Vec2> = (0..LOOKUPS).map(|_| Vec2::new(r.next_f32(), r.next_f32())).collect();
    let texel = 1.0 / SIZE as f32;
    let fp = Footprint { duvdx: Vec2::new(4.0 * texel, 0.5 * texel), duvdy: Vec2::new(-0.3 * texel, 1.5 * texel) };

    // Every filter through `lookup`, `LOOKUPS` lookups per iteration.
    let mut filters = |name: &str, lookup: &dyn Fn(TextureFilter) -> lambert::Vec4| {
        let mut group = c.benchmark_group(name);
        group.throughput(Throughput::Elements(LOOKUPS as u64));
        group.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
        for filter in TextureFilter::ALL.into_iter().filter(|f| *f != TextureFilter::Auto) {
            group.bench_function(filter.name(), |b| b.iter(|| lookup(filter)));
        }
        group.finish();
    };
    let sum = |at: &[Vec2], filter| at.iter().fold(lambert::Vec4::ZERO, |acc, &uv| acc + source.sample(uv, fp, filter));
    filters("texture/lookup", &|filter| sum(&uvs, filter));
    // A 64 × 64 tile of pixels, each 4 × 1.5 texels apart like the footprint.
    let tile: Vec<Vec2> =
        (0..LOOKUPS).map(|i| Vec2::new(0.3, 0.4) + fp.duvdx * (i % 64) as f32 + fp.duvdy * (i / 64) as f32).collect();
    filters("texture/coherent", &|filter| sum(&tile, filter));
    let lanes: Vec<V2x8> = tile
        .chunks(LANES)
        .map(|c| {
            let mut v = V2x8::ZERO;
            c.iter().enumerate().for_each(|(k, uv)| v.set(k, *uv));
            v
        })
        .collect();
    let mut fp8 = Footprint8::default();
    (0..LANES).for_each(|k| fp8.set(k, fp));
    filters("texture/lanes", &|filter| {
        lanes.iter().fold(lambert::Vec4::ZERO, |acc, uv| {
            let c = source.sample8(uv, &fp8, filter);
            acc + lambert::Vec4::new(c[0].0[0], c[1].0[3], c[2].0[5], c[3].0[7])
        })
    });

    let mut group = c.benchmark_group("texture/single");
    group.throughput(Throughput::Elements(1));
    group.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(2));
    for filter in TextureFilter::ALL.into_iter().filter(|f| *f != TextureFilter::Auto) {
        let mut k = 0usize;
        group.bench_function(filter.name(), |b| {
            b.iter(|| {
                k = (k + 1) % LOOKUPS;
                source.sample(std::hint::black_box(uvs[k]), fp, filter)
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("texture/build");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    group.bench_function("mip", |b| b.iter(|| MipChain::build(Arc::clone(&t))));
    group.bench_function("sat", |b| b.iter(|| SummedAreaTable::build(&t)));
    group.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
}
