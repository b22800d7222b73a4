//! Benchmark inputs for Lambert, kept out of the library: the peer renderers' scenes
//! ([`scenes`]: the displaced icosphere of `../shared/bench/peers/make_inputs.py`, its
//! camera, lights and material) and their ray-casting inputs ([`peers`]: primary rays, `.npy`
//! references). The `lambert bench` and `lambert bench-trace` commands and the criterion
//! benches (`cargo bench -p lambert-bench`) use them.

pub mod peers;
pub mod scenes;

pub use peers::{incoherent_rays, peer_incoherent_rays_path, peer_primary_rays, peers_root, read_npy_i32};
pub use peers::{read_npy_i32_1d, read_rays_f32, world_triangles};
pub use scenes::*;
