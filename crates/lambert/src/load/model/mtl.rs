//! Wavefront material libraries (`.mtl`), named by an OBJ's `mtllib`.
//!
//! Statements: `newmtl name`, `Ka` (ambient; defaults to `Kd`), `Kd`, `Ks`, `Ns` (shininess),
//! `Ke` (emission), `d` (transparency = 1 − d) or `Tr` (transparency), `Ni` (ior), and the
//! texture maps `map_Kd` (diffuse, sRGB), `map_Ks` (specular, sRGB), `map_Ke` (emission,
//! sRGB), `map_Bump`/`map_bump`/`bump` (bump, linear) and `norm` (normal map, linear). Other
//! statements are skipped.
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
        Ok(TextureSlot { texture: id, transform: statement.transform, strength: statement.strength })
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
        let mut finished: Vec<Material> = Vec::new();
        let finish = |cur: Option<(Material, bool)>, out: &mut Vec<Material>| {
            if let Some((mut m, ambient_given)) = cur {
                if !ambient_given {
                    m.ambient = m.diffuse;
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
                finish(current.take(), &mut finished);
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
                    m.ior = if ni > 0.0 { ni } else { 1.0 };
                    if ni <= 0.0 {
                        warnings.push(format!("{at}: Ni {ni} is not positive; using 1"));
                    }
                }
                "d" => m.transparency = (1.0 - unit(scalar(&mut words)?, warnings)).clamp(0.0, 1.0),
                "Tr" => m.transparency = unit(scalar(&mut words)?, warnings),
                "map_Kd" | "map_Ks" | "map_Ke" | "map_Bump" | "map_bump" | "bump" | "norm" => {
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
                        _ => m.textures.bump = slot,
                    }
                }
                _ => {}
            }
        }
        finish(current, &mut finished);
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
