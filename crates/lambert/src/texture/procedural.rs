//! Procedural textures, for tests and for learners: a checkerboard, a grid and a UV test
//! pattern, baked into texels at load so they go through the same wrap modes, filters and
//! MIP maps as image files (the checkerboard on a receding plane is the classic aliasing
//! demonstration of the notes' "Minification").

use super::texels::Texels;
use crate::math::Vec3;
use crate::names::named_enum;

named_enum! {
    /// A procedural texture's pattern (scene file: `{ pattern = "checker", ... }`).
    pub enum Pattern: "texture pattern" {
        /// `cells × cells` squares alternating between the two colours.
        Checker = "checker",
        /// Lines of the first colour, about 1/16 of a cell wide, on the second, `cells` per side.
        Grid = "grid",
        /// Red rising with u and green with v over a faint checkerboard of `cells` squares, so
        /// the orientation and the seams of a mapping are visible.
        UvTest = "uv_test",
    }
}

/// A procedural texture: pattern, size and colours (linear RGB).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Procedural {
    /// The pattern.
    pub pattern: Pattern,
    /// Width and height in texels.
    pub size: u32,
    /// Cells per side.
    pub cells: u32,
    /// The two colours.
    pub colors: [Vec3; 2],
}

impl Procedural {
    /// `pattern` at 256 texels, 8 cells, white (0.9) on dark grey (0.1).
    pub fn new(pattern: Pattern) -> Self {
        Self { pattern, size: 256, cells: 8, colors: [Vec3::splat(0.9), Vec3::splat(0.1)] }
    }

    /// The texels (linear float RGB: no alpha channel, so an opacity slot reads the
    /// pattern's grey).
    ///
    /// # Errors
    /// A size of 0 or past the image limits, or 0 cells.
    pub fn bake(&self) -> crate::Result<Texels> {
        crate::image::check_size(self.size, self.size)?;
        if self.cells == 0 || self.cells > self.size {
            return Err(crate::Error::invalid("cells", format!("{} cells in {} texels", self.cells, self.size)));
        }
        let n = self.size;
        let cell = |x: u32| (x as u64 * self.cells as u64 / n as u64) as u32;
        let [a, b] = self.colors;
        let line = (n / self.cells / 16).max(1);
        let texels: Vec<[f32; 3]> = (0..n)
            .flat_map(|y| (0..n).map(move |x| (x, y)))
            .map(|(x, y)| {
                let c = match self.pattern {
                    Pattern::Checker => {
                        if (cell(x) + cell(y)) % 2 == 0 {
                            a
                        } else {
                            b
                        }
                    }
                    Pattern::Grid => {
                        // A texel is on a line when it starts a cell (or the last line closes the image).
                        let on = |i: u32| (i * self.cells) % n < self.cells * line || i >= n - line;
                        if on(x) || on(y) {
                            a
                        } else {
                            b
                        }
                    }
                    Pattern::UvTest => {
                        let (u, v) = ((x as f32 + 0.5) / n as f32, 1.0 - (y as f32 + 0.5) / n as f32);
                        let k = if (cell(x) + cell(y)) % 2 == 0 { 0.25 } else { 0.0 };
                        Vec3::new(u, v, k)
                    }
                };
                c.to_array()
            })
            .collect();
        Texels::new(n, n, false, super::texels::TexelData::Rgb32F(texels))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_have_their_cells() {
        let t = Procedural { cells: 4, size: 16, ..Procedural::new(Pattern::Checker) }.bake().unwrap();
        let [a, b] = Procedural::new(Pattern::Checker).colors;
        assert_eq!(t.fetch(0, 0).truncate(), a);
        assert_eq!(t.fetch(4, 0).truncate(), b);
        assert_eq!(t.fetch(4, 4).truncate(), a);
        assert_eq!(t.fetch(15, 15).truncate(), a);
        let g = Procedural { cells: 4, size: 64, ..Procedural::new(Pattern::Grid) }.bake().unwrap();
        assert_eq!(g.fetch(0, 7).truncate(), a, "the first column is a line");
        assert_eq!(g.fetch(16, 7).truncate(), a, "each cell starts with a line");
        assert_eq!(g.fetch(7, 7).truncate(), b);
        let uv = Procedural::new(Pattern::UvTest).bake().unwrap();
        let (bl, tr) = (uv.fetch(0, 255), uv.fetch(255, 0));
        assert!(bl.x < 0.01 && bl.y < 0.01 && tr.x > 0.99 && tr.y > 0.99, "u right, v up");
        assert!(Procedural { cells: 0, ..Procedural::new(Pattern::Grid) }.bake().is_err());
        assert!(Procedural { size: 0, ..Procedural::new(Pattern::Grid) }.bake().is_err());
    }
}
