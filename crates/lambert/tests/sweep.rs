//! Real assets render as their authors meant (issue 10): every model of `../shared/assets`
//! (beside the repository), loaded as `lambert render model` would, rendered by both
//! renderers; no image may be flat (a silhouette of one colour), and a textured model must
//! show its textures (the image without them differs). Compiled as ignored when that folder
//! is absent (see `build.rs`).

mod common;

use lambert::{Film, Loaded, Prepared, RenderSettings, Renderer, Vec3};
use std::path::Path;

fn render(loaded: &Loaded, renderer: Renderer) -> Film {
    let mut s = RenderSettings { renderer, ..loaded.settings.clone() };
    (s.film.width, s.film.height, s.sampling.spp) = (96, 72, 1);
    s.film.aovs = vec![lambert::Aov::ObjectId];
    lambert::render(&Prepared::new(loaded.scene.clone()).unwrap(), &s).unwrap()
}

/// The colours of the pixels an object covers.
fn covered(film: &Film) -> Vec<Vec3> {
    let Some(lambert::AovImage::Id(ids)) = film.aov(lambert::Aov::ObjectId) else { panic!("no ids") };
    film.color.pixels().iter().zip(ids.pixels()).filter(|(_, &id)| id != u32::MAX).map(|(c, _)| *c).collect()
}

/// The standard deviation of the luminance of `colors`.
fn spread(colors: &[Vec3]) -> f32 {
    let l: Vec<f32> = colors.iter().map(|c| c.dot(Vec3::splat(1.0 / 3.0))).collect();
    let mean = l.iter().sum::<f32>() / l.len().max(1) as f32;
    (l.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / l.len().max(1) as f32).sqrt()
}

/// Whether every triangle of the scene lies in one plane (all its vertex normals agree).
fn planar(loaded: &Loaded) -> bool {
    let mut normals = loaded.scene.meshes.iter().flat_map(|m| m.normals.iter().flatten());
    let Some(first) = normals.next().copied() else { return false };
    loaded.scene.objects.len() == 1 && normals.all(|n| n.dot(first) > 0.999)
}

#[test]
#[cfg_attr(not(shared_assets), ignore = "needs ../shared/assets beside the repository (absent)")]
fn every_shared_asset_renders_shaded_and_textured_in_both_renderers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets");
    assert!(root.is_dir(), "{} is absent: rebuild the tests to ignore this one", root.display());
    let mut files = Vec::new();
    common::model_files(&root, &mut files);
    assert!(files.len() >= 20, "{files:?}");
    for f in files {
        let loaded = lambert::load(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let textured = loaded.scene.materials.iter().any(|m| {
            let t = &m.textures;
            t.diffuse.is_some() || t.emission.is_some() || t.normal.is_some() || t.bump.is_some()
        });
        let mut bare = loaded.clone();
        for m in &mut bare.scene.materials {
            m.textures = Default::default();
        }
        for renderer in [Renderer::Raster, Renderer::Raytrace] {
            let film = render(&loaded, renderer);
            let px = covered(&film);
            assert!(px.len() >= 50, "{} ({renderer:?}): the model covers {} pixels", f.display(), px.len());
            let s = spread(&px);
            // Shading alone varies a lit model's luminance by far more than this, unless it is
            // one plane (the Cameras sample's quad), which the default lights light evenly.
            assert!(s > 0.01 || planar(&loaded), "{} ({renderer:?}) is flat: luminance spread {s}", f.display());
            let mut detail = 0.0;
            if textured {
                let plain = covered(&render(&bare, renderer));
                let n = px.len().min(plain.len());
                detail = px.iter().zip(&plain).map(|(a, b)| (*a - *b).abs().max_element()).sum::<f32>() / n as f32;
                // The mean per-pixel change the textures make (Suzanne, a metal whose base colour
                // texture is an almost even grey, makes the least: about 0.01).
                assert!(detail > 0.005, "{} ({renderer:?}): its textures do not show ({detail})", f.display());
            }
            println!("{} ({renderer:?}): {} pixels, spread {s:.3}, texture detail {detail:.3}", f.display(), px.len());
        }
    }
}
