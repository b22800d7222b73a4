//! Render settings: the per-concern settings of every algorithm, composed in one place
//! above the renderers, and ONE table of flat keys through which users set them.
//!
//! Each concern's settings live with its algorithm ([`FilmSettings`] with the film,
//! [`SamplingSettings`] with the sampling module, [`ShadingSettings`] with shading,
//! [`RasterSettings`] with the rasterizer, [`TraceSettings`] with the ray tracer,
//! [`OutputSettings`] with the image writers); [`RenderSettings`] composes them.
//!
//! Users name settings by flat keys (`width`, `spp`, `visibility`, `painter_key`, ...): the
//! scene file's `[render]` table, the CLI's `--set key=value` and dedicated flags, and (later)
//! Python keyword arguments all go through [`RenderSettings::set`], which looks the key up in
//! [`KEYS`] (`keys.rs`). That table is the one place where a key, its valid values, its default and its
//! meaning are written; unknown keys get a "did you mean".
//!
//! `set` checks each value's type and range; [`RenderSettings::validate`] checks what only
//! the whole can tell (the pixel count, `reversed_z` with `depth_format`).

mod keys;
mod value;

pub use keys::{Key, KEYS};
pub use value::{Value, Values};

use crate::film::FilmSettings;
use crate::image::OutputSettings;
use crate::names::named_enum;
use crate::raster::visibility::{BspSettings, PainterSettings, Visibility, VisibilityKind};
use crate::raster::zbuffer::DepthFormat;
use crate::raster::RasterSettings;
use crate::sampling::SamplingSettings;
use crate::shading::ShadingSettings;
use crate::trace::TraceSettings;
use crate::{Error, Result};

named_enum! {
    /// Which renderer draws the image (setting `renderer`).
    #[derive(Default)]
    pub enum Renderer: "renderer" {
        /// The z-buffer rasterizer (with the painter's algorithm and BSP trees as options).
        #[default]
        Raster = "raster",
        /// The Whitted ray tracer, with the distributions of distributed ray tracing (area
        /// lights, glossy reflection, depth of field).
        Raytrace = "raytrace",
        /// The path tracer (global illumination).
        Path = "path",
        /// The light tracer (forward ray tracing: paths from the lights, joined to the eye).
        LightTrace = "lighttrace",
    }
}

/// Every setting of a render, composed per concern. Set fields directly, or by key with
/// [`RenderSettings::set`] (the keys are listed in [`KEYS`] and `docs/scene-format.md`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderSettings {
    /// Which pipeline renders.
    pub renderer: Renderer,
    /// Index of the scene camera.
    pub camera: usize,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Image size and extra outputs.
    pub film: FilmSettings,
    /// Samples per pixel, their pattern, the seed.
    pub sampling: SamplingSettings,
    /// Default shading mode and specular model.
    pub shading: ShadingSettings,
    /// The rasterizer's settings (culling, z-buffer, visibility method).
    pub raster: RasterSettings,
    /// The ray tracer's settings.
    pub trace: TraceSettings,
    /// Exposure and tone map of 8-bit outputs.
    pub output: OutputSettings,
    /// The settings of the visibility methods not in use, kept so that `painter_key` (or
    /// `bsp_partition`, ...) may be set before or after `visibility`, in any order, and
    /// survive a switch to another method and back. The method in use carries its own
    /// settings in [`RasterSettings::visibility`].
    pub inactive: InactiveMethods,
}

/// The settings of the hidden-surface methods that are not in use.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InactiveMethods {
    /// The painter's algorithm's, used when `visibility` becomes `"painter"`.
    pub painter: PainterSettings,
    /// The BSP tree's, used when `visibility` becomes `"bsp"`.
    pub bsp: BspSettings,
}
impl RenderSettings {
    /// Sets the setting `key` to `value` (the one path of the scene file, `--set`, the CLI's
    /// flags and the Python keyword arguments).
    ///
    /// ```
    /// let mut s = lambert::RenderSettings::default();
    /// s.set("width", 320).unwrap();
    /// s.set("visibility", "painter").unwrap();
    /// s.set("aovs", vec!["depth", "object_id"]).unwrap();
    /// assert_eq!(s.film.width, 320);
    /// assert!(s.set("widht", 320).unwrap_err().to_string().contains("did you mean 'width'"));
    /// ```
    ///
    /// # Errors
    /// An unknown key, a value of the wrong type, a name that is not one of the key's
    /// choices, or a number out of the key's range; the error names the key.
    pub fn set(&mut self, key: &str, value: impl Into<Value>) -> Result<()> {
        let k = keys::key(key)?;
        (k.set)(self, &value.into()).map_err(|reason| Error::invalid(key, reason))
    }

    /// [`RenderSettings::set`] from `key=value` text as the command line's `--set` writes it
    /// (the value parsed by [`Value::parse`]).
    ///
    /// # Errors
    /// No `=`, an empty key, or as [`RenderSettings::set`].
    pub fn set_assignment(&mut self, assignment: &str) -> Result<()> {
        let (key, value) = assignment
            .split_once('=')
            .ok_or_else(|| Error::invalid("--set", format!("'{assignment}' is not key=value")))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(Error::invalid("--set", format!("'{assignment}' has an empty key")));
        }
        self.set(key, Value::parse(value))
    }

    /// `self` with `key` set to `value` (for building settings in one expression).
    ///
    /// # Errors
    /// As [`RenderSettings::set`].
    pub fn with(mut self, key: &str, value: impl Into<Value>) -> Result<Self> {
        self.set(key, value)?;
        Ok(self)
    }

    /// The current value of the setting `key`.
    ///
    /// # Errors
    /// An unknown key.
    pub fn get(&self, key: &str) -> Result<Value> {
        Ok((keys::key(key)?.get)(self))
    }

    /// Checks what no single key can: the pixel count, the crop inside the image, and
    /// `reversed_z` with `depth_format`
    /// (and, for settings whose fields were written directly, every range).
    ///
    /// # Errors
    /// Names the setting.
    pub fn validate(&self) -> Result<()> {
        crate::image::check_size(self.film.width, self.film.height)?;
        self.film.check_crop()?;
        if self.raster.depth.reversed_z && self.raster.depth.format != DepthFormat::Float32 {
            return Err(Error::invalid("reversed_z", "needs depth_format = \"float32\" (fixed point gains nothing)"));
        }
        self.check_sampling()?;
        // Fields written directly skip `set`'s checks: run every key's value through it again.
        // Setting a key to its own value changes nothing, so one scratch copy serves them all.
        let mut scratch = self.clone();
        for k in KEYS {
            (k.set)(&mut scratch, &(k.get)(self)).map_err(|reason| Error::invalid(k.name, reason))?;
        }
        Ok(())
    }

    /// The sampling settings that depend on the renderer: the rasterizer's MSAA limit, and
    /// what a time-limited render needs (the ray tracer, a pattern and sampler whose sample i
    /// does not depend on the sample count).
    fn check_sampling(&self) -> Result<()> {
        let s = &self.sampling;
        if self.renderer == Renderer::LightTrace && self.film.aovs.contains(&crate::film::Aov::Variance) {
            return Err(Error::invalid(
                "aovs",
                "'variance' is a pixel's own samples' spread; the light tracer's paths land on any pixel (use renderer = \"path\")",
            ));
        }
        let max = crate::raster::MAX_MSAA_SPP;
        if self.renderer == Renderer::Raster && s.spp > max {
            return Err(Error::invalid(
                "spp",
                format!("{} is more than the rasterizer's {max} MSAA samples per pixel (renderer = \"raster\"); the ray tracer takes up to {}", s.spp, crate::sampling::MAX_SPP),
            ));
        }
        if s.time_limit > 0.0 {
            if self.renderer == Renderer::Raster {
                return Err(Error::invalid(
                    "time_limit",
                    "the rasterizer renders all its samples in one pass; time-limited rendering needs renderer = \"raytrace\", \"path\" or \"lighttrace\"",
                ));
            }
            if !s.pattern.is_open_ended() {
                return Err(Error::invalid(
                    "time_limit",
                    format!("needs an open-ended sample_pattern (sobol or random), whose samples do not depend on spp; not '{}'", s.pattern.name()),
                ));
            }
            if s.sampler == crate::sampling::SamplerKind::Stratified {
                return Err(Error::invalid(
                    "time_limit",
                    "needs sampler sobol or random: the stratified sampler's strata depend on spp",
                ));
            }
        }
        Ok(())
    }

    pub(super) fn set_visibility(&mut self, kind: VisibilityKind) {
        match self.raster.visibility {
            Visibility::Painter(p) => self.inactive.painter = p,
            Visibility::Bsp(b) => self.inactive.bsp = b,
            Visibility::ZBuffer => {}
        }
        self.raster.visibility = match kind {
            VisibilityKind::ZBuffer => Visibility::ZBuffer,
            VisibilityKind::Painter => Visibility::Painter(self.inactive.painter),
            VisibilityKind::Bsp => Visibility::Bsp(self.inactive.bsp),
        };
    }

    pub(super) fn painter(&self) -> PainterSettings {
        match self.raster.visibility {
            Visibility::Painter(p) => p,
            _ => self.inactive.painter,
        }
    }

    pub(super) fn painter_mut(&mut self) -> &mut PainterSettings {
        match &mut self.raster.visibility {
            Visibility::Painter(p) => p,
            _ => &mut self.inactive.painter,
        }
    }

    pub(super) fn bsp(&self) -> BspSettings {
        match self.raster.visibility {
            Visibility::Bsp(b) => b,
            _ => self.inactive.bsp,
        }
    }

    pub(super) fn bsp_mut(&mut self) -> &mut BspSettings {
        match &mut self.raster.visibility {
            Visibility::Bsp(b) => b,
            _ => &mut self.inactive.bsp,
        }
    }

    /// A copy with another renderer (tests and comparisons).
    pub fn with_renderer(&self, renderer: Renderer) -> Self {
        Self { renderer, ..self.clone() }
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::Aov;
    use crate::raster::visibility::painter::PainterKey;
    use crate::shading::ShadingMode;

    #[test]
    fn assignments_parse_toml_or_fall_back_to_strings() {
        let mut s = RenderSettings::default();
        for a in
            ["width=64", "shading=gouraud", "cull_backfaces=true", "aovs=[\"depth\", \"object_id\"]", "exposure = -1.5"]
        {
            s.set_assignment(a).unwrap();
        }
        assert_eq!(s.film.width, 64);
        assert_eq!(s.shading.mode, ShadingMode::Gouraud);
        assert!(s.raster.cull_backfaces);
        assert_eq!(s.film.aovs, vec![Aov::Depth, Aov::ObjectId]);
        assert_eq!(s.output.exposure, -1.5);
        s.validate().unwrap();
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_key() {
        let mut s = RenderSettings::default();
        let e = s.set_assignment("widht=64").unwrap_err().to_string();
        assert!(e.contains("widht") && e.contains("did you mean 'width'"), "{e}");
        let e = s.set_assignment("shading=toon").unwrap_err().to_string();
        assert!(e.contains("toon") && e.contains("flat, gouraud, phong"), "{e}");
        let e = s.set_assignment("width=0").unwrap_err().to_string();
        assert!(e.contains("width") && e.contains("1..=32768"), "{e}");
        let e = s.set("spp", "many").unwrap_err().to_string();
        assert!(e.contains("spp") && e.contains("expected an integer"), "{e}");
        assert!(s.set_assignment("novalue").is_err());
        let e = s.set("seed", u64::MAX).unwrap_err().to_string();
        assert!(e.contains("seed") && e.contains("18446744073709551615 is not in 0..="), "{e}");
        let e = s.set_assignment("seed=18446744073709551615").unwrap_err().to_string();
        assert!(e.contains("is not in 0..="), "{e}");
        let e = s.set("xyzzy_plugh", 1).unwrap_err().to_string();
        assert!(e.contains("valid settings: renderer, width"), "{e}");
        assert_eq!(s, RenderSettings::default(), "failed sets change nothing");
    }

    #[test]
    fn every_key_round_trips_its_default() {
        for k in KEYS {
            let mut s = RenderSettings::default();
            s.set(k.name, k.default_value()).unwrap_or_else(|e| panic!("{}: {e}", k.name));
            assert_eq!(s, RenderSettings::default(), "{}", k.name);
            assert_eq!(s.get(k.name).unwrap(), k.default_value());
        }
        let names: std::collections::HashSet<_> = KEYS.iter().map(|k| k.name).collect();
        assert_eq!(names.len(), KEYS.len(), "no key twice");
    }

    #[test]
    fn method_settings_survive_any_order() {
        let a =
            RenderSettings::default().with("painter_key", "max").and_then(|s| s.with("visibility", "painter")).unwrap();
        let b =
            RenderSettings::default().with("visibility", "painter").and_then(|s| s.with("painter_key", "max")).unwrap();
        assert_eq!(a.raster.visibility, b.raster.visibility);
        assert_eq!(a.raster.visibility, Visibility::Painter(PainterSettings { key: PainterKey::Max, check: true }));
        // Switching away and back keeps them.
        let c = a.with("visibility", "bsp").and_then(|s| s.with("visibility", "painter")).unwrap();
        assert_eq!(c.raster.visibility, b.raster.visibility);
        let d = RenderSettings::default().with("seed", 7).and_then(|s| s.with("visibility", "bsp")).unwrap();
        assert!(matches!(d.raster.visibility, Visibility::Bsp(BspSettings { seed: 7, .. })));
    }

    #[test]
    fn validate_checks_combinations_and_direct_fields() {
        let mut s = RenderSettings::default();
        s.raster.depth.reversed_z = true;
        s.raster.depth.format = DepthFormat::Fixed24;
        assert!(s.validate().unwrap_err().to_string().contains("reversed_z"));
        let mut s = RenderSettings::default();
        s.sampling.spp = 100_000;
        assert!(s.validate().unwrap_err().to_string().contains("spp"));
        let mut s = RenderSettings::default();
        s.sampling.spp = 1000;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("spp") && e.contains("rasterizer's 64"), "{e}");
        s.renderer = Renderer::Raytrace;
        s.validate().unwrap();
        s.set("time_limit", 2.5).unwrap();
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("time_limit") && e.contains("sobol or random") && e.contains("rotated-grid"), "{e}");
        s.set("sample_pattern", "sobol").unwrap();
        s.validate().unwrap();
        s.set("sampler", "stratified").unwrap();
        assert!(s.validate().unwrap_err().to_string().contains("strata"));
        s.set("sampler", "random").unwrap();
        s.renderer = Renderer::Raster;
        s.sampling.spp = 4;
        assert!(s.validate().unwrap_err().to_string().contains("renderer = \"raytrace\""));
        let e = RenderSettings::default().set("filter", "lanczos").unwrap_err().to_string();
        assert!(e.contains("filter") && e.contains("box, tent, gaussian, mitchell"), "{e}");
        let e = RenderSettings::default().set("filter_radius", 9.0).unwrap_err().to_string();
        assert!(e.contains("filter_radius") && e.contains("more than 8"), "{e}");
        assert!(RenderSettings::default().set("time_limit", -1.0).is_err());
        let mut s = RenderSettings::default();
        s.output.exposure = f32::NAN;
        assert!(s.validate().unwrap_err().to_string().contains("exposure"));
    }
}
