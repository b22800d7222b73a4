//! Lambert's TOML scene files: cameras, materials, lights and a node hierarchy of shapes and
//! model files, plus the `[render]` settings table.
//!
//! The format is documented field by field in `docs/scene-format.md`. In short:
//!
//! ```toml
//! background = [0.02, 0.02, 0.03]          # linear RGB
//! [render]                                  # keys of RenderSettings, passed through
//! width = 320
//! [[camera]]
//! eye = [0, 1, 4]
//! look_at = [0, 0.5, 0]
//! [[material]]
//! name = "red"
//! diffuse = [0.8, 0.1, 0.1]
//! [[light]]
//! type = "point"
//! position = [2, 4, 3]
//! [[object]]
//! shape = "sphere"
//! center = [0, 0.5, 0]
//! radius = 0.5
//! material = "red"
//! ```
//!
//! Loading happens in two passes over the text: serde/toml deserializes the file into the
//! `schema` structs (unknown fields and wrong types fail there, and `Ctx::toml_error`
//! turns toml's byte span into a 1-based line), then the builders (`camera`, `material`,
//! `light`, `object`) check the semantics and fill a [`Scene`]. Each builder error names
//! the file, the line of the offending key (or of the table that lacks it) and the field.
//!
//! Transforms compose as T · R · S per node and parent × child down the hierarchy, so a
//! child's world transform is `world_from_parent * parent_from_child`.

mod camera;
mod light;
mod material;
mod object;
mod schema;

use crate::load::access::Files;
use crate::load::Loaded;
use crate::scene::{MaterialId, Scene, TextureId};
use crate::settings::{RenderSettings, Value};
use crate::{Error, FileLoc, Result};
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Reads and loads a scene file.
///
/// # Errors
/// When the file cannot be read, or as [`parse`].
pub(crate) fn load(path: &Path, files: Files) -> Result<Loaded> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        let column = at - bytes[..at].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1) + 1;
        Error::parse(
            FileLoc::line(path, line),
            format!("byte {:#04x} at column {column} is not UTF-8 text (scene files are UTF-8)", bytes[at]),
        )
    })?;
    parse(&text, path, files)
}

/// Loads a scene from the text of a scene file. `path` names the file in error messages,
/// and relative file references (meshes, textures) are resolved against its folder.
///
/// The `[render]` table's keys go through [`RenderSettings::set`] one by one, so a typo or a
/// bad value names its line.
///
/// # Errors
/// [`Error::Parse`] naming the file, the line and the field for malformed TOML, unknown
/// fields, wrong types, and semantic errors (unknown material, missing file, bad shape
/// parameters, degenerate cameras or transforms); finally [`Scene::validate`]'s errors,
/// wrapped with the file.
pub(crate) fn parse(text: &str, path: &Path, files: Files) -> Result<Loaded> {
    if text.trim().is_empty() {
        return Err(Error::parse(FileLoc::file(path), "the file is empty (a scene needs a [[camera]] and objects)"));
    }
    let ctx = Ctx::new(Some(text), path);
    let doc: schema::SceneDoc = toml::from_str(text).map_err(|e| ctx.toml_error(&e))?;
    build(&ctx, doc, files)
}

/// Loads a scene from any serde source with the scene file's structure (a table built in
/// code, a Python dict): the same schema and checks as [`parse`], with errors naming the
/// field (but no line). File references resolve against `base`, which also names the scene
/// in messages.
///
/// # Errors
/// As [`parse`].
pub(crate) fn from_deserializer<'de, D: serde::Deserializer<'de>>(d: D, base: &Path, files: Files) -> Result<Loaded>
where
    D::Error: std::fmt::Display,
{
    let name = base.join("<scene>");
    let ctx = Ctx::new(None, &name);
    let doc: schema::SceneDoc =
        serde::Deserialize::deserialize(d).map_err(|e| Error::parse(FileLoc::file(&name), e.to_string()))?;
    build(&ctx, doc, files)
}

fn build(ctx: &Ctx, doc: schema::SceneDoc, files: Files) -> Result<Loaded> {
    let mut settings = RenderSettings::default();
    for (key, value) in &doc.render {
        let fail = |e: String| Error::parse(ctx.render_key_loc(key), e);
        let value = Value::from_toml(value).map_err(fail)?;
        settings.set(key, value).map_err(|e| fail(e.to_string()))?;
    }
    let mut b = Builder::new(ctx, files);
    if let Some(bg) = doc.background {
        let bg = crate::math::Vec3::from(bg.0);
        if !bg.is_finite() || bg.min_element() < 0.0 {
            return Err(ctx.error(&(0..0), Some("background"), "", format!("{bg} must be finite and ≥ 0")));
        }
        b.scene.background = bg;
    }
    b.materials(&doc.material)?;
    b.cameras(&doc.camera)?;
    b.lights(&doc.light)?;
    b.objects(&doc.object)?;
    b.area_lights(&doc.light)?;
    if let Some(env) = &doc.environment {
        b.environment(env)?;
    }

    let Builder { scene, files, .. } = b;
    scene.validate().map_err(|e| Error::parse(FileLoc::file(ctx.path), e.to_string()))?;
    Ok(Loaded { scene, settings, sources: files.sources, warnings: files.warnings })
}

/// The text being parsed (if the scene came from text), for turning byte offsets into lines.
pub(crate) struct Ctx<'a> {
    path: &'a Path,
    /// The text; `None` for scenes from other sources, whose errors have no line.
    text: Option<&'a str>,
}

impl<'a> Ctx<'a> {
    fn new(text: Option<&'a str>, path: &'a Path) -> Self {
        Self { path, text }
    }

    /// The 1-based line of a byte offset (1 without text).
    fn line_at(&self, offset: usize) -> usize {
        let text = self.text.unwrap_or_default();
        let offset = offset.min(text.len());
        text.as_bytes()[..offset].iter().filter(|&&b| b == b'\n').count() + 1
    }

    /// The line of a byte offset, if the scene came from text.
    fn line_of(&self, offset: usize) -> Option<usize> {
        self.text.map(|_| self.line_at(offset))
    }

    /// The byte offset of `key = ...` (or `key.sub = ...`) inside `span`, if written there.
    /// An empty key (TOML's `'' = ...`) is never located: every position would match it
    /// (and the search would not advance).
    fn key_offset(&self, span: &Range<usize>, key: &str) -> Option<usize> {
        if key.is_empty() {
            return None;
        }
        let s = self.text?.get(span.clone())?;
        let mut from = 0;
        while let Some(i) = s[from..].find(key) {
            let at = from + i;
            let before = s[..at].trim_end_matches([' ', '\t']).chars().next_back();
            let starts_key = before.is_none_or(|c| matches!(c, '\n' | '{' | ','));
            let rest = s[at + key.len()..].trim_start_matches([' ', '\t']);
            if starts_key && (rest.starts_with('=') || rest.starts_with('.')) {
                return Some(span.start + at);
            }
            from = at + key.len();
        }
        None
    }

    /// The line of `key` inside the table at `span`, or the table's first line.
    fn key_line(&self, span: &Range<usize>, key: Option<&str>) -> usize {
        let at = key.and_then(|k| self.key_offset(span, k)).unwrap_or(span.start);
        self.line_at(at)
    }

    /// Where the `[render]` key `key` is written: in the `[render]` table, or as a dotted
    /// `render.key` anywhere.
    fn render_key_loc(&self, key: &str) -> FileLoc {
        let text = self.text.unwrap_or_default();
        let table = text.find("[render]").map(|start| {
            let end = text[start + 1..].find("\n[").map_or(text.len(), |i| start + 1 + i);
            start..end
        });
        let at = table
            .clone()
            .and_then(|span| self.key_offset(&span, key))
            .or_else(|| self.key_offset(&(0..text.len()), &format!("render.{key}")))
            // A key the text search cannot find (quoted, or empty): the table's line.
            .or(table.map(|span| span.start));
        let field = if key.is_empty() { "render.''".to_string() } else { key.to_string() };
        FileLoc { path: self.path.to_path_buf(), line: at.and_then(|a| self.line_of(a)), field: Some(field) }
    }

    /// An error about `key` (or the whole table when `None`) of the table at `span`, which
    /// messages call `label` (e.g. `object 'ball'`).
    fn error(&self, span: &Range<usize>, key: Option<&str>, label: &str, message: impl Into<String>) -> Error {
        Error::parse(self.loc(span, key, label), message)
    }

    /// Where `key` (or the whole table when `None`) of the table at `span` is: its line and
    /// field.
    fn loc(&self, span: &Range<usize>, key: Option<&str>, label: &str) -> FileLoc {
        let field = match (label.is_empty(), key) {
            (true, Some(k)) => Some(k.to_string()),
            (false, Some(k)) => Some(format!("{label}.{k}")),
            (false, None) => Some(label.to_string()),
            (true, None) => None,
        };
        let line = self.text.map(|_| self.key_line(span, key));
        FileLoc { path: self.path.to_path_buf(), line, field }
    }

    /// A toml/serde error with the line of its span and, when it can be told, the field.
    fn toml_error(&self, e: &toml::de::Error) -> Error {
        let message = e.message().trim().replace('\n', "; ");
        let line = e.span().map(|s| self.line_at(s.start));
        let field = unknown_field(&message).or_else(|| e.span().and_then(|s| self.key_before(s.start)));
        Error::parse(FileLoc { path: self.path.to_path_buf(), line, field }, message)
    }

    /// The key of the `key = value` whose value starts on the same line before `offset`.
    fn key_before(&self, offset: usize) -> Option<String> {
        let text = self.text?;
        let offset = offset.min(text.len());
        let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
        let head = &text[line_start..offset];
        let eq = head.rfind('=')?;
        let key = head[..eq].rsplit(['{', ',']).next()?.trim().trim_matches('"');
        (!key.is_empty() && !key.contains(char::is_whitespace)).then(|| key.to_string())
    }
}

/// The field named by serde's "unknown field `x`" message.
fn unknown_field(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `")?;
    Some(rest[..rest.find('`')?].to_string())
}

/// Scene building state shared by the builders.
pub(crate) struct Builder<'a> {
    ctx: &'a Ctx<'a>,
    scene: Scene,
    /// The load's file access: every file read, the warnings, the decoded textures.
    files: Files,
    /// Material ids by name, with the line that defined them.
    materials: HashMap<String, (MaterialId, Option<usize>)>,
    /// The built-in material for objects that name none, once it is needed.
    default_material: Option<MaterialId>,
    /// Decoded textures by file and colour space.
    textures: HashMap<(PathBuf, bool, crate::scene::WrapMode, Option<crate::texture::TextureFilter>), TextureId>,
    /// Model files already loaded, by resolved path.
    models: HashMap<PathBuf, Scene>,
}

impl<'a> Builder<'a> {
    fn new(ctx: &'a Ctx<'a>, files: Files) -> Self {
        Self {
            ctx,
            scene: Scene::default(),
            files,
            materials: HashMap::new(),
            default_material: None,
            textures: HashMap::new(),
            models: HashMap::new(),
        }
    }

    /// Resolves a file reference by the access rules ([`Files::resolve`]): relative to the
    /// scene file, confined to the scene's folder, a regular file.
    fn existing_file(&mut self, span: &Range<usize>, key: &str, label: &str, reference: &str) -> Result<PathBuf> {
        let at = self.ctx.loc(span, Some(key), label);
        self.files.resolve(&at, reference)
    }
}

/// Checks that the values are finite and returns them as a vector.
fn finite3(ctx: &Ctx<'_>, span: &Range<usize>, key: &str, label: &str, v: [f32; 3]) -> Result<crate::math::Vec3> {
    let v = crate::math::Vec3::from(v);
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ctx.error(span, Some(key), label, format!("{v} is not finite")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_keys_are_found_in_the_text() {
        let text = "a = 1\n[[object]]\nname = \"x\"\n  radius = 2\nchildren = [{ name = \"y\", size = 3 }]\n";
        let path = Path::new("s.toml");
        let ctx = Ctx::new(Some(text), path);
        assert_eq!(ctx.line_at(0), 1);
        assert_eq!(ctx.line_at(text.find("radius").unwrap()), 4);
        let span = text.find("[[object]]").unwrap()..text.len();
        assert_eq!(ctx.key_line(&span, Some("radius")), 4);
        assert_eq!(ctx.key_line(&span, Some("size")), 5);
        // `name` inside a string is not a key; a missing key falls back to the table.
        assert_eq!(ctx.key_line(&span, Some("absent")), 2);
        assert_eq!(ctx.key_before(text.find('2').unwrap()).as_deref(), Some("radius"));
        assert_eq!(ctx.key_before(text.find('3').unwrap()).as_deref(), Some("size"));
        assert_eq!(unknown_field("unknown field `radus`, expected one of").as_deref(), Some("radus"));
    }
}
