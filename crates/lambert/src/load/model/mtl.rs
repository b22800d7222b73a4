//! Wavefront material libraries (`.mtl`), named by an OBJ's `mtllib`.
//!
//! Statements: `newmtl name`, `Ka` (ambient; defaults to `Kd`), `Kd`, `Ks`, `Ns` (shininess),
//! `Ke` (emission), `d` (transparency = 1 − d) or `Tr` (transparency), `Ni` (ior, > 0, else
//! 1.5 with a warning), `Tf` (the transmission filter colour), `illum` (below), and the
//! texture maps `map_Kd` (diffuse, sRGB), `map_Ks` (specular, sRGB), `map_Ke` (emission,
//! sRGB), `map_Bump`/`map_bump`/`bump` (bump, linear), `norm` (normal map, linear) and
//! `map_d` (opacity, linear: the image's alpha, or its grey when it has none). Other
//! statements are skipped. Colours and `d`/`Tr` out of range are clamped with a warning.
//!
//! `illum n` selects the specification's illumination model; it is applied when the material
//! is complete (the statements may come in any order), from the material's values:
//!
//! | illum | the specification | Lambert |
//! | --- | --- | --- |
//! | (none) | — | as 2 |
//! | 0 | colour on, ambient off | constant colour: emission = `Kd` (and `map_Kd`), replacing `Ke`; ambient, diffuse, specular 0 |
//! | 1 | colour on, ambient on | diffuse only: specular 0 |
//! | 2 | highlight on | ambient + diffuse + specular, as given |
//! | 3 | reflection on, ray trace on | 2 + mirror: reflectivity = max(`Ks`), or 1 when `Ks` is 0 (the file asks for a mirror but gives no weight) |
//! | 4 | glass on, ray trace on | 2 + glass: transparency from `d`/`Tr`, ior `Ni`, reflectivity = max(`Ks`) (may be 0: the ray tracer's Fresnel split of the transmitted light reflects too) |
//! | 5 | Fresnel mirror | as 3 (the mirror's Fresnel term is not modelled) |
//! | 6 | refraction, Fresnel off | as 4 |
//! | 7 | refraction, Fresnel on | as 4 (Fresnel weighting is the render setting `fresnel`, for every material) |
//! | 8 | reflection, ray trace off | as 3 (reflections are always ray traced) |
//! | 9 | glass on, ray trace off | as 4 with specular 0 |
//! | 10 | casts shadows onto invisible surfaces | not supported: as 1, with a warning |
//! | other | — | as 2, with a warning (also for a negative or non-integer value) |
//!
//! The dissolve (`d`/`Tr`, and `map_d`) means two things, by the model. In a glass model (4, 6,
//! 7, 9) it is the refracted share: transparency = 1 − `d`, with `Ni` and `Tf`; a glass model
//! whose `d`/`Tr` leave it opaque is rendered opaque, with a warning, as Blender renders it
//! (its importer takes alpha from `d` only). In every other model it is coverage, as Blender,
//! assimp and three.js read it: a material with `d` below 1 or a `map_d` is alpha blended
//! ([`crate::scene::AlphaMode::Blend`]) with opacity `d` (times the map), in both renderers,
//! and nothing refracts. `Tf` filters the transmitted light: it is the colour of the glass,
//! not how much light passes.
//!
//! Texture statements are `map_xx [options] file`; the file name is the rest of the line
//! after the options, so it may contain spaces. The options of the MTL specification:
//!
//! | option | arguments | effect |
//! | --- | --- | --- |
//! | `-s` | u [v [w]] | scale: uv' = s ⊙ uv + o (defaults 1; w ignored) → the slot's `transform` |
//! | `-o` | u [v [w]] | offset o in the same map (defaults 0; w ignored) |
//! | `-clamp` | on \| off | on: [`WrapMode::Clamp`] in u and v (else repeat) |
//! | `-bm` | mult | the slot's `strength` (the bump map's height scale) |
//! | `-blendu`, `-blendv`, `-cc` | on \| off | skipped |
//! | `-boost`, `-texres` | value | skipped |
//! | `-mm` | base [gain] | skipped |
//! | `-t` | u [v [w]] | skipped (turbulence) |
//! | `-imfchan` | r \| g \| b \| m \| l \| z | skipped |
//! | `-type` | name | skipped (reflection map type) |
//!
//! Optional numeric arguments are taken while the next word is a finite number and a word
//! is left for the file name. A malformed option (`-s abc`, `-bm` without a number, `-clamp
//! yes`) or an unknown one is ignored with a warning naming the MTL file and line, as assimp
//! and Blender do. The word in its place is taken as its bad value unless it is the last word
//! (the file name), starts with `-` (the next option), or begins the name of a file that
//! exists (`-bm my map.png` with `my map.png` beside the MTL file).

use super::texture::{self, ColorSpace};
use crate::load::access::Files;
use crate::math::{Affine2, Mat2, Vec2, Vec3};
use crate::scene::{Material, Scene, TextureId, TextureSlot, WrapMode};
use crate::{Error, FileLoc, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The largest `Ns` (shininess) kept: beyond it a highlight is far below one pixel.
const MAX_NS: f32 = 1e4;

/// The index of refraction used when `Ni` is not positive (common glass, the default).
const DEFAULT_NI: f32 = 1.5;

/// Applies illumination model `model` (0 ..= 10) to a complete material, as the module's
/// table says; `at` (file:line of the `illum` statement) names it in warnings.
fn apply_illum(m: &mut Material, model: u8, at: &str, warnings: &mut Vec<String>) {
    let ks = m.specular.max_element();
    let mirror = if ks > 0.0 { ks } else { 1.0 };
    let no_highlight = |m: &mut Material| {
        m.specular = Vec3::ZERO;
        m.textures.specular = None;
    };
    let glass = |m: &mut Material, warnings: &mut Vec<String>| {
        m.reflectivity = ks;
        if m.transparency <= 0.0 {
            warnings.push(format!(
                "{at}: illum {model} asks for glass, but 'd'/'Tr' leave material '{}' opaque; it is rendered \
                 opaque (give 'd' below 1 for glass)",
                m.name
            ));
        }
    };
    match model {
        0 => {
            m.emission = m.diffuse;
            m.textures.emission = m.textures.diffuse.take();
            m.ambient = Vec3::ZERO;
            m.diffuse = Vec3::ZERO;
            no_highlight(m);
        }
        1 => no_highlight(m),
        3 | 5 | 8 => m.reflectivity = mirror,
        4 | 6 | 7 => glass(m, warnings),
        9 => {
            glass(m, warnings);
            no_highlight(m);
        }
        10 => {
            warnings.push(format!(
                "{at}: illum 10 (casting shadows onto invisible surfaces) is not supported; rendered as illum 1"
            ));
            no_highlight(m);
        }
        _ => {} // 2, and what the parser already turned into 2
    }
}

/// Whether illumination model `model` is one of the glass models (4, 6, 7, 9), whose
/// dissolve is refraction.
fn is_glass(model: u8) -> bool {
    matches!(model, 4 | 6 | 7 | 9)
}

/// A material of a model other than glass that `d`/`Tr` or `map_d` make see-through: alpha
/// blended, its opacity the dissolve (as Blender, assimp and three.js read it), instead of
/// the ray tracer's refraction.
fn see_through(m: &mut Material) {
    if m.transparency > 0.0 || m.textures.opacity.is_some() {
        m.alpha_mode = crate::scene::AlphaMode::Blend;
        m.opacity = 1.0 - m.transparency;
        m.transparency = 0.0;
    }
}

/// Scene textures made for MTL maps, by (file, colour space, clamped): shared by every
/// library of one OBJ.
pub(super) type TextureCache = HashMap<(PathBuf, ColorSpace, bool), TextureId>;

/// What a texture statement asks for.
#[derive(Clone, Debug, PartialEq)]
struct TextureStatement {
    /// The file name (the words after the options, joined by single spaces).
    file: String,
    /// uv' = s ⊙ uv + o from `-s` and `-o`.
    transform: Affine2,
    /// `-clamp on`.
    clamp: bool,
    /// `-bm`.
    strength: f32,
}

/// The arguments an option takes.
enum Args {
    /// `min ..= max` finite numbers.
    Numbers(usize, usize),
    /// One word of a fixed set (empty: any word).
    Word(&'static [&'static str]),
}

fn args_of(option: &str) -> Option<Args> {
    const ON_OFF: &[&str] = &["on", "off"];
    Some(match option {
        "-s" | "-o" | "-t" => Args::Numbers(1, 3),
        "-mm" => Args::Numbers(1, 2),
        "-bm" | "-boost" | "-texres" => Args::Numbers(1, 1),
        "-clamp" | "-blendu" | "-blendv" | "-cc" => Args::Word(ON_OFF),
        "-imfchan" => Args::Word(&["r", "g", "b", "m", "l", "z"]),
        "-type" => Args::Word(&[]),
        _ => return None,
    })
}

fn finite(word: &str) -> Option<f32> {
    word.parse::<f32>().ok().filter(|v| v.is_finite())
}

/// Parses the words after a texture keyword; `None` when no word is left for the file name.
/// `is_file` tells whether a file name exists; problems with options go to `warn`.
fn texture_statement(
    words: &[&str],
    is_file: impl Fn(&str) -> bool,
    mut warn: impl FnMut(String),
) -> Option<TextureStatement> {
    let (mut scale, mut offset) = (Vec2::ONE, Vec2::ZERO);
    let (mut clamp, mut strength) = (false, 1.0);
    let mut k = 0;
    // The last word is always (part of) the file name, never an option.
    while k + 1 < words.len() && words[k].starts_with('-') {
        let option = words[k];
        k += 1;
        // Whether the word at `k` is a bad value to consume: not the file name, not an
        // option, not the start of an existing file's name.
        let bad_value = |k: usize| k + 1 < words.len() && !words[k].starts_with('-') && !is_file(&words[k..].join(" "));
        match args_of(option) {
            None => {
                // Unknown: skipped with the word after it (if a file name remains).
                let skipped = if bad_value(k) {
                    k += 1;
                    format!(" with '{}'", words[k - 1])
                } else {
                    String::new()
                };
                warn(format!("unknown texture option '{option}' skipped{skipped}"));
            }
            Some(Args::Numbers(min, max)) => {
                let mut values = Vec::with_capacity(max);
                while values.len() < max && k + 1 < words.len() {
                    let Some(v) = finite(words[k]) else { break };
                    values.push(v);
                    k += 1;
                }
                if values.len() < min {
                    let found = if bad_value(k) {
                        k += 1;
                        format!(", found '{}'", words[k - 1])
                    } else {
                        String::new()
                    };
                    warn(format!("texture option '{option}' needs a number{found}; the option is ignored"));
                    continue;
                }
                let v2 = |default: f32| Vec2::new(values[0], values.get(1).copied().unwrap_or(default));
                match option {
                    "-s" => scale = v2(1.0),
                    "-o" => offset = v2(0.0),
                    "-bm" => strength = values[0],
                    _ => {} // skipped
                }
            }
            Some(Args::Word(allowed)) => {
                let word = words[k];
                if k + 1 < words.len() && (allowed.is_empty() || allowed.contains(&word)) {
                    k += 1;
                    if option == "-clamp" {
                        clamp = word == "on";
                    }
                    continue;
                }
                let found = if bad_value(k) {
                    k += 1;
                    format!(", found '{word}'")
                } else {
                    String::new()
                };
                let expected = if allowed.is_empty() { "a name".to_string() } else { allowed.join(" | ") };
                warn(format!("texture option '{option}' needs {expected}{found}; the option is ignored"));
            }
        }
    }
    (k < words.len()).then(|| TextureStatement {
        file: words[k..].join(" "),
        transform: Affine2::from_mat2_translation(Mat2::from_diagonal(scale), offset),
        clamp,
        strength,
    })
}

/// One MTL file's parse: where its maps are looked for, and what it adds to.
pub(super) struct Library<'a> {
    /// The `.mtl` file.
    pub path: &'a Path,
    /// The scene its textures are added to.
    pub scene: &'a mut Scene,
    /// The load's file access.
    pub files: &'a mut Files,
    /// Textures already made (shared across libraries).
    pub textures: &'a mut TextureCache,
    /// What was wrong but recovered from, each naming the file and line.
    pub warnings: &'a mut Vec<String>,
}

impl Library<'_> {
    fn at(&self, n: usize) -> FileLoc {
        FileLoc::line(self.path, n)
    }

    /// The slot of a texture statement's words on line `n`, loading its texture.
    fn texture(&mut self, n: usize, args: &str, space: ColorSpace) -> Result<TextureSlot> {
        let words: Vec<&str> = args.split_ascii_whitespace().collect();
        let at = format!("{}:{n}", self.path.display());
        let folder = self.path.parent().unwrap_or(Path::new(""));
        let is_file = |name: &str| folder.join(name.replace('\\', "/")).is_file();
        let warnings = &mut *self.warnings;
        let statement = texture_statement(&words, is_file, |w| warnings.push(format!("{at}: {w}")))
            .ok_or_else(|| Error::parse(self.at(n), "texture statement without a file name"))?;
        let full = self.files.resolve(&self.at(n), &statement.file)?;
        let key = (full.clone(), space, statement.clamp);
        let id = match self.textures.get(&key) {
            Some(&id) => id,
            None => {
                let mut t = texture::texture(&full, self.files.texture(&full, space)?);
                if statement.clamp {
                    t.wrap_u = WrapMode::Clamp;
                    t.wrap_v = WrapMode::Clamp;
                }
                self.scene.textures.push(t);
                let id = (self.scene.textures.len() - 1) as TextureId;
                self.textures.insert(key, id);
                id
            }
        };
        Ok(TextureSlot { texture: id, transform: statement.transform, strength: statement.strength, uv_set: 0 })
    }

    /// Parses the library's text into its materials, in file order.
    ///
    /// # Errors
    /// A malformed statement, a statement before any `newmtl`, a missing or undecodable
    /// texture file: each names the MTL file and line.
    pub fn parse(&mut self, text: &str) -> Result<Vec<Material>> {
        let mtl = self.path;
        let err = |n: usize, msg: String| Error::parse(FileLoc::line(mtl, n), msg);
        let mut current: Option<(Material, bool)> = None; // (material, ambient given)
        let mut illum: Option<(u8, usize)> = None; // (model, line) of the current material
        let mut finished: Vec<Material> = Vec::new();
        let finish = |cur: Option<(Material, bool)>,
                      illum: Option<(u8, usize)>,
                      out: &mut Vec<Material>,
                      warnings: &mut Vec<String>| {
            if let Some((mut m, ambient_given)) = cur {
                if !ambient_given {
                    m.ambient = m.diffuse;
                }
                if let Some((model, n)) = illum {
                    apply_illum(&mut m, model, &format!("{}:{n}", mtl.display()), warnings);
                }
                if !illum.is_some_and(|(model, _)| is_glass(model)) {
                    see_through(&mut m);
                }
                out.push(m);
            }
        };
        for (i, line) in text.lines().enumerate() {
            let n = i + 1;
            let line = match line.find('#') {
                Some(i) => &line[..i],
                None => line,
            };
            let mut words = line.split_ascii_whitespace();
            let Some(keyword) = words.next() else { continue };
            // `keyword` ends at ASCII whitespace: skip only that before it (a line starting
            // with other whitespace, a vertical tab or U+00A0, has it inside its keyword).
            let rest = line.trim_start_matches(|c: char| c.is_ascii_whitespace())[keyword.len()..].trim();
            if keyword == "newmtl" {
                finish(current.take(), illum.take(), &mut finished, self.warnings);
                if rest.is_empty() {
                    return Err(err(n, "'newmtl' without a name".into()));
                }
                current = Some((Material { name: rest.into(), ..Material::default() }, false));
                continue;
            }
            let Some((m, ambient_given)) = current.as_mut() else {
                if matches!(keyword, "Ka" | "Kd" | "Ks" | "Ke" | "Ns" | "Ni" | "d" | "Tr")
                    || keyword.starts_with("map_")
                {
                    return Err(err(n, format!("'{keyword}' before any 'newmtl'")));
                }
                continue;
            };
            let at = format!("{}:{n}", mtl.display());
            let nonnegative = |c: Vec3, warnings: &mut Vec<String>| {
                if c.min_element() < 0.0 {
                    warnings.push(format!("{at}: '{keyword}' {c} is negative; clamped to 0"));
                }
                c.max(Vec3::ZERO)
            };
            let unit = |v: f32, warnings: &mut Vec<String>| {
                if !(0.0..=1.0).contains(&v) {
                    warnings.push(format!("{at}: '{keyword}' {v} is outside 0 ..= 1; clamped"));
                }
                v.clamp(0.0, 1.0)
            };
            let color = |words: &mut std::str::SplitAsciiWhitespace| -> Result<Vec3> {
                let vals: Vec<f32> = words
                    .map(|w| w.parse::<f32>().map_err(|_| err(n, format!("'{keyword}': '{w}' is not a number"))))
                    .collect::<Result<_>>()?;
                let c = match vals.len() {
                    1 => Vec3::splat(vals[0]),
                    3 => Vec3::new(vals[0], vals[1], vals[2]),
                    k => return Err(err(n, format!("'{keyword}' needs r g b, found {k} values"))),
                };
                if !c.is_finite() {
                    return Err(err(n, format!("'{keyword}' is not finite")));
                }
                Ok(c)
            };
            let scalar = |words: &mut std::str::SplitAsciiWhitespace| -> Result<f32> {
                match words.next().map(str::parse::<f32>) {
                    Some(Ok(v)) if v.is_finite() => Ok(v),
                    _ => Err(err(n, format!("'{keyword}' needs a number"))),
                }
            };
            let warnings = &mut *self.warnings;
            match keyword {
                "Ka" => {
                    m.ambient = nonnegative(color(&mut words)?, warnings);
                    *ambient_given = true;
                }
                "Kd" => m.diffuse = nonnegative(color(&mut words)?, warnings),
                "Ks" => m.specular = nonnegative(color(&mut words)?, warnings),
                "Ke" => m.emission = nonnegative(color(&mut words)?, warnings),
                "Ns" => {
                    let ns = scalar(&mut words)?;
                    m.shininess = ns.clamp(0.0, MAX_NS);
                    if m.shininess != ns {
                        warnings.push(format!("{at}: Ns {ns} is outside 0 ..= {MAX_NS}; clamped to {}", m.shininess));
                    }
                }
                "Ni" => {
                    let ni = scalar(&mut words)?;
                    m.ior = if ni > 0.0 { ni } else { DEFAULT_NI };
                    if ni <= 0.0 {
                        warnings.push(format!("{at}: Ni {ni} is not positive; using {DEFAULT_NI}"));
                    }
                }
                "Tf" if matches!(rest.split_ascii_whitespace().next(), Some("spectral" | "xyz")) => {
                    warnings
                        .push(format!("{at}: 'Tf {rest}' (a spectral or CIE XYZ filter) is not supported; ignored"));
                }
                "Tf" => {
                    let c = color(&mut words)?;
                    m.transmission = c.clamp(Vec3::ZERO, Vec3::ONE);
                    if m.transmission != c {
                        warnings.push(format!("{at}: 'Tf' {c} is outside 0 ..= 1; clamped"));
                    }
                }
                "illum" => {
                    let word = words.next().unwrap_or("");
                    illum = match word.parse::<u8>() {
                        Ok(model) if model <= 10 => Some((model, n)),
                        _ => {
                            warnings.push(format!(
                                "{at}: 'illum' needs an illumination model (an integer 0 ..= 10), found '{word}'; \
                                 using 2"
                            ));
                            None
                        }
                    };
                }
                "d" => m.transparency = (1.0 - unit(scalar(&mut words)?, warnings)).clamp(0.0, 1.0),
                "Tr" => m.transparency = unit(scalar(&mut words)?, warnings),
                "map_Kd" | "map_Ks" | "map_Ke" | "map_Bump" | "map_bump" | "bump" | "norm" | "map_d" => {
                    let space = match keyword {
                        "map_Kd" | "map_Ks" | "map_Ke" => ColorSpace::Srgb,
                        _ => ColorSpace::Linear,
                    };
                    let slot = Some(self.texture(n, rest, space)?);
                    match keyword {
                        "map_Kd" => m.textures.diffuse = slot,
                        "map_Ks" => m.textures.specular = slot,
                        "map_Ke" => m.textures.emission = slot,
                        "norm" => m.textures.normal = slot,
                        "map_d" => m.textures.opacity = slot,
                        _ => m.textures.bump = slot,
                    }
                }
                _ => {}
            }
        }
        finish(current, illum, &mut finished, self.warnings);
        Ok(finished)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The statement of `args` and its warnings.
    fn statement(args: &str) -> (Option<TextureStatement>, Vec<String>) {
        let words: Vec<&str> = args.split_ascii_whitespace().collect();
        let mut warnings = Vec::new();
        let s = texture_statement(&words, |name| name == "my map.png", |w| warnings.push(w));
        (s, warnings)
    }

    fn uv(s: &TextureStatement, u: f32, v: f32) -> Vec2 {
        s.transform.transform_point2(Vec2::new(u, v))
    }

    /// The materials of an MTL text, and the warnings.
    fn library(text: &str) -> (Vec<Material>, Vec<String>) {
        let path = Path::new("m.mtl");
        let (mut scene, mut files) = (Scene::default(), Files::new(path, &Default::default()).unwrap());
        let (mut textures, mut warnings) = (TextureCache::new(), Vec::new());
        let mut lib =
            Library { path, scene: &mut scene, files: &mut files, textures: &mut textures, warnings: &mut warnings };
        let materials = lib.parse(text).unwrap();
        (materials, warnings)
    }

    #[test]
    fn illumination_models_map_onto_the_material_model() {
        // The statements of every material but the model, which may come first.
        let body = "Kd 0.5 0.25 0\nKs 0.4 0.2 0.1\nNs 50\nd 0.25\nNi 1.33\nTf 1 0.5 0.25\n";
        let text: String = (0..=10).map(|k| format!("newmtl m{k}\nillum {k}\n{body}")).collect();
        let (m, w) = library(&format!("{text}newmtl none\n{body}"));
        let (kd, ks) = (Vec3::new(0.5, 0.25, 0.0), Vec3::new(0.4, 0.2, 0.1));
        let none = &m[11];
        assert_eq!((none.diffuse, none.ambient, none.specular, none.reflectivity), (kd, kd, ks, 0.0));
        // Not glass: the dissolve is coverage (blended, opacity d), not refraction.
        assert_eq!((none.transparency, none.ior, none.transmission), (0.0, 1.33, Vec3::new(1.0, 0.5, 0.25)));
        assert_eq!((none.alpha_mode, none.opacity), (crate::scene::AlphaMode::Blend, 0.25));
        // 2 is what no model gives.
        assert_eq!(Material { name: "none".into(), ..m[2].clone() }, *none);
        // 0: constant colour.
        assert_eq!(
            (m[0].emission, m[0].diffuse, m[0].ambient, m[0].specular),
            (kd, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO)
        );
        // 1 and 10: no highlight.
        for k in [1, 10] {
            assert_eq!((m[k].specular, m[k].diffuse, m[k].reflectivity), (Vec3::ZERO, kd, 0.0), "illum {k}");
        }
        // 3, 5, 8: mirrors weighted by Ks; 4, 6, 7, 9: glass (transparency from d) reflecting by Ks.
        for k in [3, 4, 5, 6, 7, 8, 9] {
            let (transparency, mode) = if is_glass(k as u8) {
                (0.75, crate::scene::AlphaMode::Opaque)
            } else {
                (0.0, crate::scene::AlphaMode::Blend)
            };
            assert_eq!((m[k].reflectivity, m[k].transparency, m[k].ior), (0.4, transparency, 1.33), "illum {k}");
            assert_eq!(m[k].alpha_mode, mode, "illum {k}");
            assert_eq!(m[k].specular, if k == 9 { Vec3::ZERO } else { ks }, "illum {k}");
        }
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with("m.mtl:") && w[0].contains("illum 10") && w[0].contains("as illum 1"), "{w:?}");
    }

    #[test]
    fn mirrors_without_ks_and_opaque_glass_and_bad_values() {
        let (m, w) = library(
            "newmtl mirror\nillum 3\nnewmtl glass\nKs 0.1\nillum 7\nnewmtl tex\nillum 0\nKe 1 1 1\n\
             newmtl bad\nillum 11\nillum 2.5\nillum -1\nillum\nNi 0\nTf 2 0.5 -1\nTf spectral f.rfl 1\n",
        );
        assert_eq!((m[0].reflectivity, m[0].specular), (1.0, Vec3::ZERO), "a mirror without Ks reflects fully");
        assert_eq!((m[1].reflectivity, m[1].transparency), (0.1, 0.0), "opaque glass stays opaque");
        assert!(w[0].contains("m.mtl:5: illum 7 asks for glass") && w[0].contains("'glass' opaque"), "{w:?}");
        assert_eq!(m[2].emission, Material::default().diffuse, "illum 0 emits Kd, replacing Ke");
        let bad = &m[3];
        assert_eq!((bad.ior, bad.transmission, bad.specular), (1.5, Vec3::new(1.0, 0.5, 0.0), Vec3::ZERO));
        let w = w[1..].to_vec();
        assert_eq!(w.len(), 7, "{w:?}");
        for (warning, needle) in w.iter().zip([
            "m.mtl:10: 'illum' needs an illumination model (an integer 0 ..= 10), found '11'; using 2",
            "m.mtl:11: 'illum' needs an illumination model (an integer 0 ..= 10), found '2.5'",
            "m.mtl:12: 'illum' needs an illumination model (an integer 0 ..= 10), found '-1'",
            "m.mtl:13: 'illum' needs an illumination model (an integer 0 ..= 10), found ''",
            "m.mtl:14: Ni 0 is not positive; using 1.5",
            "m.mtl:15: 'Tf' [2, 0.5, -1] is outside 0 ..= 1; clamped",
            "m.mtl:16: 'Tf spectral f.rfl 1'",
        ]) {
            assert!(warning.starts_with(needle), "{warning} vs {needle}");
        }
    }

    #[test]
    fn scale_and_offset_make_the_slot_transform() {
        let (s, w) = statement("-s 2 3 1 -o 0.25 0.5 0 wood.png");
        let s = s.unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(s.file, "wood.png");
        // uv' = s ⊙ uv + o.
        assert_eq!(uv(&s, 0.0, 0.0), Vec2::new(0.25, 0.5));
        assert_eq!(uv(&s, 1.0, 1.0), Vec2::new(2.25, 3.5));
        // v and w are optional: v defaults to 1 for -s and 0 for -o.
        let s = statement("-s 2 -o 0.5 wood.png").0.unwrap();
        assert_eq!(uv(&s, 1.0, 1.0), Vec2::new(2.5, 1.0));
        // No options: identity, strength 1, repeat.
        let s = statement("plain.png").0.unwrap();
        assert_eq!((s.transform, s.strength, s.clamp), (Affine2::IDENTITY, 1.0, false));
        // Negative numbers are numbers, not options.
        let s = statement("-o -0.5 -1 t.png").0.unwrap();
        assert_eq!(uv(&s, 0.0, 0.0), Vec2::new(-0.5, -1.0));
    }

    #[test]
    fn every_spec_option_is_skipped_with_its_arguments() {
        let (s, w) = statement(
            "-blendu off -blendv on -boost 2.5 -mm 0.1 0.9 -t 0.1 0.2 -texres 512 -cc on -imfchan l -type sphere \
             -clamp on -bm 0.25 my bump map.png",
        );
        let s = s.unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(s.file, "my bump map.png", "the rest of the line is the file name");
        assert!(s.clamp);
        assert_eq!(s.strength, 0.25);
        assert_eq!(s.transform, Affine2::IDENTITY);
        // -mm with one number, -t with three; -clamp off.
        let (s, w) = statement("-mm 0.5 -t 1 2 3 -clamp off t.png");
        let s = s.unwrap();
        assert!(w.is_empty() && s.file == "t.png" && !s.clamp, "{w:?}");
        // A numeric file name after a full option is still the file name.
        assert_eq!(statement("-bm 2 7").0.unwrap().file, "7");
        assert_eq!(statement("-s 1 2 3 4").0.unwrap().file, "4");
    }

    #[test]
    fn malformed_options_are_ignored_with_warnings() {
        // A word that is not a number in a number's place is the option's bad value.
        let (s, w) = statement("-s abc -o 0.5 0.5 t.png");
        let s = s.unwrap();
        assert_eq!(s.file, "t.png");
        assert_eq!(uv(&s, 1.0, 1.0), Vec2::new(1.5, 1.5), "-s ignored, -o kept");
        assert_eq!(w, ["texture option '-s' needs a number, found 'abc'; the option is ignored"]);
        // No number before the file name: nothing is consumed.
        let (s, w) = statement("-bm t.png");
        let s = s.unwrap();
        assert_eq!((s.file.as_str(), s.strength), ("t.png", 1.0));
        assert_eq!(w, ["texture option '-bm' needs a number; the option is ignored"]);
        // Nor when the next word is the next option.
        let (s, w) = statement("-s -clamp on t.png");
        assert!(s.unwrap().clamp && w.len() == 1 && w[0].contains("'-s' needs a number"), "{w:?}");
        // Non-finite numbers are malformed.
        let (s, w) = statement("-bm nan t.png");
        assert_eq!(s.unwrap().strength, 1.0);
        assert!(w[0].contains("found 'nan'"), "{w:?}");
        // A switch with another word, or none.
        let (s, w) = statement("-clamp yes t.png");
        assert!(
            !s.unwrap().clamp && w[0] == "texture option '-clamp' needs on | off, found 'yes'; the option is ignored"
        );
        let (_, w) = statement("-imfchan q t.png");
        assert!(w[0].contains("needs r | g | b | m | l | z, found 'q'"), "{w:?}");
        // Unknown options are skipped with one word, as before.
        let (s, w) = statement("-halo 2 t.png");
        assert_eq!(
            (s.unwrap().file.as_str(), w[0].as_str()),
            ("t.png", "unknown texture option '-halo' skipped with '2'")
        );
        // Not when the words from it on name an existing file.
        let (s, w) = statement("-bm my map.png");
        assert_eq!(s.unwrap().file, "my map.png");
        assert_eq!(w, ["texture option '-bm' needs a number; the option is ignored"]);
        // The last word is the file name even when it starts with '-'.
        assert_eq!(statement("-dash.png").0.unwrap().file, "-dash.png");
        assert_eq!(statement("-bm 0.5 -dash.png").0.unwrap().file, "-dash.png");
        // No words: no statement.
        assert_eq!(statement("").0, None);
    }
}
