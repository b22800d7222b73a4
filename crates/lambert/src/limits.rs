//! Resource limits: the bounds that keep the cost of every input in proportion to its size,
//! each with the environment variable that overrides it.
//!
//! A file from a stranger may declare far more than it holds: a glTF DAG whose instancing
//! expands to 2⁴⁰ placements, a 1 MB gzip stream that inflates to gigabytes, an accessor of
//! 2³¹ elements that are not in the file, a PNG header claiming 40000 × 40000 texels. Each such
//! expansion is counted before it is built and refused past its limit, with an error that
//! names the file, the field and the variable to set. A user with a real need (a 400-million
//! triangle scan, a 16k render) raises the limit for one run: `LAMBERT_MAX_IMAGE_PIXELS=268435456
//! lambert render …`. The values are read when they are checked; an unparsable value is
//! ignored (the default holds).
//!
//! Limits that are ranges of render settings (samples per pixel, threads, bounces) are not
//! here: they are checked with the setting (see `lambert settings`).

/// One limit: its default and the environment variable that overrides it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limit {
    /// The environment variable that overrides the default (a plain integer).
    pub env: &'static str,
    /// The limit when the variable is unset or not a number.
    pub default: u64,
    /// The unit of the value, for messages (`MiB`, `pixels` …).
    pub unit: &'static str,
    /// What it bounds.
    pub what: &'static str,
}

impl Limit {
    /// The limit in force: the environment's value if it parses, else the default.
    pub fn get(&self) -> u64 {
        std::env::var(self.env).ok().and_then(|v| v.trim().parse().ok()).unwrap_or(self.default)
    }

    /// `set VAR=<unit> to allow more`, for error messages.
    pub fn hint(&self) -> String {
        format!("set {}=<{}> to allow more", self.env, self.unit)
    }
}

/// Pixels of a rendered image or a decoded texture: 2²⁶ (8192 × 8192). The film of such an
/// image takes 0.8 GB of float RGB, and up to about 5 GB more with every AOV.
pub const IMAGE_PIXELS: Limit = Limit {
    env: "LAMBERT_MAX_IMAGE_PIXELS",
    default: 1 << 26,
    unit: "pixels",
    what: "pixels of a rendered image or a decoded texture",
};

/// Bytes a compressed model (`.ply.gz`) may inflate to: 1 GiB, about 30 million triangles of
/// binary PLY.
pub const INFLATED_MIB: Limit =
    Limit { env: "LAMBERT_MAX_INFLATED_MIB", default: 1024, unit: "MiB", what: "size a `.ply.gz` inflates to" };

/// Placements a glTF node hierarchy may expand to (each node once per path from a root):
/// 2²², counted before anything is built.
pub const GLTF_NODE_PLACEMENTS: Limit = Limit {
    env: "LAMBERT_MAX_GLTF_PLACEMENTS",
    default: 1 << 22,
    unit: "placements",
    what: "node placements a glTF hierarchy expands to",
};

/// Elements of a glTF accessor without a buffer view (zeros, or a sparse accessor's base,
/// which are not in the file): 2²⁶, about 800 MB of positions. Accessors with a buffer view
/// are bounded by the file itself.
pub const GLTF_DATALESS_ELEMENTS: Limit = Limit {
    env: "LAMBERT_MAX_GLTF_DATALESS_ELEMENTS",
    default: 1 << 26,
    unit: "elements",
    what: "elements of a glTF accessor whose data is not in the file",
};

/// Triangles that displacement mapping may make in one scene, over all its displaced
/// meshes: 2²⁴ (a few hundred bytes of scene file can ask a 2-triangle quad for any number),
/// counted before each mesh is built.
pub const DISPLACED_TRIANGLES: Limit = Limit {
    env: "LAMBERT_MAX_DISPLACED_TRIANGLES",
    default: 1 << 24,
    unit: "triangles",
    what: "triangles displacement mapping makes in one scene",
};

/// Every limit, for documentation and listings.
pub const ALL: [Limit; 5] =
    [IMAGE_PIXELS, INFLATED_MIB, GLTF_NODE_PLACEMENTS, GLTF_DATALESS_ELEMENTS, DISPLACED_TRIANGLES];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_limit_is_documented_with_its_variable() {
        let doc = include_str!("../../../docs/reliability.md");
        for l in ALL {
            assert!(doc.contains(&format!("`{}`", l.env)), "docs/reliability.md does not name {}", l.env);
            assert!(l.env.starts_with("LAMBERT_MAX_") && l.default > 0);
        }
    }
}
