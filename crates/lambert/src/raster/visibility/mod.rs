//! Visibility algorithms other than the z-buffer, as self-contained building blocks the
//! rasterizer calls (the notes' "Painter's Algorithm" and "Binary Space Partitioning Trees"):
//!
//! - [`bsp`]: 3D BSP trees over triangles: Sutherland–Hodgman splitting, least-crossing
//!   partition choice, back-to-front traversal for any viewpoint from one tree.
//! - [`bsp2d`]: the notes' 2D case over oriented line segments, with an SVG drawing of the
//!   partition lines and of the tree.
//! - [`painter`]: the painter's sort keys (minimum, maximum, centroid depth) and the detector
//!   of what the painter cannot order: cyclic overlap and interpenetration.

pub mod bsp;
pub mod bsp2d;
pub mod painter;

pub use bsp::BspSettings;

crate::names::named_enum! {
    /// The name of a hidden-surface method (setting `visibility`).
    #[derive(Default)]
    pub enum VisibilityKind: "visibility method" {
        /// The z-buffer.
        #[default]
        ZBuffer = "zbuffer",
        /// The painter's algorithm.
        Painter = "painter",
        /// A BSP tree.
        Bsp = "bsp",
    }
}

/// Settings of the painter's algorithm (keys `painter_key`, `painter_check`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PainterSettings {
    /// The sort key (min, max or centroid depth of a triangle).
    pub key: painter::PainterKey,
    /// Look for cyclic overlap and interpenetration in the view and report them in the render
    /// log (costs about as much as the render on large meshes).
    pub check: bool,
}

impl Default for PainterSettings {
    fn default() -> Self {
        Self { key: painter::PainterKey::Min, check: true }
    }
}

/// How hidden surfaces are removed (notes: "Visibility"), with each method's own settings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Visibility {
    /// Per-sample depth test against the z-buffer.
    #[default]
    ZBuffer,
    /// Painter's algorithm: primitives sorted by depth, drawn farthest first, no depth test.
    Painter(PainterSettings),
    /// A BSP tree traversed back to front for the viewpoint, no depth test.
    Bsp(BspSettings),
}

impl Visibility {
    /// The method's name.
    pub fn kind(&self) -> VisibilityKind {
        match self {
            Visibility::ZBuffer => VisibilityKind::ZBuffer,
            Visibility::Painter(_) => VisibilityKind::Painter,
            Visibility::Bsp(_) => VisibilityKind::Bsp,
        }
    }

    /// Whether samples are depth-tested (only the z-buffer tests; the other methods draw in
    /// an order that makes the test unnecessary).
    pub fn depth_test(&self) -> bool {
        match self {
            Visibility::ZBuffer => true,
            Visibility::Painter(_) | Visibility::Bsp(_) => false,
        }
    }
}
