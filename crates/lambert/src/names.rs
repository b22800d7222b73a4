//! One home for the user-facing names of every choice: [`named_enum!`] declares an enum
//! whose variants each have one name, with `FromStr`, `Display`, serde `Deserialize` (from
//! the name), the list of names for help texts, and errors that list the valid names and
//! suggest the nearest one ("did you mean").
//!
//! The enums themselves live with their algorithms (`ShadingMode` in `shading`,
//! `AccelKind` in `trace::accel`, ...); this module only gives them their names.

/// Declares a fieldless enum with one user-facing name per variant.
///
/// ```text
/// named_enum! {
///     /// How the z-buffer stores depth.
///     #[derive(Default)]
///     pub enum DepthFormat: "depth format" {
///         /// 32-bit float.
///         #[default]
///         Float32 = "float32",
///         /// 24-bit fixed point.
///         Fixed24 = "fixed24",
///     }
/// }
/// ```
///
/// The string after the colon names the kind of value in error messages.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $what:literal {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; $crate::names::count(&[$($text),+])] = [$($name::$variant),+];
            /// Every variant's name, in declaration order (for help texts).
            pub const NAMES: &'static [&'static str] = &[$($text),+];

            /// The variant's name, as settings, files and the command line spell it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::names::UnknownName;
            fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| $crate::names::UnknownName::new($what, s, Self::NAMES))
            }
        }

        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
                let s = <std::borrow::Cow<'de, str> as serde::Deserialize>::deserialize(d)?;
                s.parse().map_err(serde::de::Error::custom)
            }
        }
    };
}

pub(crate) use named_enum;

/// The number of names (the length of a named enum's `ALL`).
pub const fn count(names: &[&str]) -> usize {
    names.len()
}

/// A name that is not one of the valid ones.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What kind of value was asked for ("shading mode").
    pub kind: &'static str,
    /// What was given.
    pub given: String,
    /// The valid names.
    pub valid: &'static [&'static str],
}

impl UnknownName {
    /// The error for `given`, which is none of `valid`.
    pub fn new(kind: &'static str, given: &str, valid: &'static [&'static str]) -> Self {
        Self { kind, given: given.to_string(), valid }
    }
}

impl std::fmt::Display for UnknownName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "unknown {} '{}' (expected one of {}){}", self.kind, self.given, self.valid.join(", "), {
            did_you_mean(&self.given, self.valid.iter().copied())
        })
    }
}

impl std::error::Error for UnknownName {}

impl From<UnknownName> for crate::Error {
    fn from(e: UnknownName) -> Self {
        crate::Error::invalid(e.kind, e.to_string())
    }
}

/// `"; did you mean 'x'?"` for the candidate nearest to `given` by edit distance, when it
/// is near enough to be a typo (at most a third of the longer word's letters differ), else
/// an empty string.
pub fn did_you_mean<'a>(given: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    // A suggestion must be within a third of the longer word's length; the distance is at
    // least the difference in length, so most candidates are skipped before the quadratic
    // distance, and the distance itself stops as soon as it cannot beat the best so far (a
    // 16 KB garbage key, or a fuzzer's hundred unknown keys, would otherwise cost
    // milliseconds).
    let n = given.chars().count();
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let m = c.chars().count();
        let allowed = n.max(m) / 3;
        let limit = best.map_or(allowed, |(d, _)| allowed.min(d.saturating_sub(1)));
        if n.abs_diff(m) > limit {
            continue;
        }
        if let Some(d) = edit_distance_within(given, c, limit) {
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, c));
            }
        }
    }
    match best {
        Some((d, c)) if d > 0 => format!("; did you mean '{c}'?"),
        _ => String::new(),
    }
}

/// The Levenshtein distance between two strings (insertions, deletions, substitutions),
/// counting a swap of two neighbouring letters as one edit.
#[cfg(test)]
pub fn edit_distance(a: &str, b: &str) -> usize {
    edit_distance_within(a, b, usize::MAX).unwrap_or(usize::MAX)
}

/// [`edit_distance`] if it is at most `limit`, else `None` (found as soon as a whole row of
/// the dynamic programme exceeds `limit`).
pub fn edit_distance_within(a: &str, b: &str, limit: usize) -> Option<usize> {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    // Rows of the dynamic programme: two back (for swaps), previous, current.
    let mut prev2 = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        let mut row_min = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                cur[j] = cur[j].min(prev2[j - 2] + 1);
            }
            row_min = row_min.min(cur[j]);
        }
        // Every later cell descends from this row (a swap reads two rows back, but only
        // adds to a cell at least as large as its row's minimum minus one step back):
        // once the minimum of two consecutive rows exceeds the limit, so does the result.
        if row_min > limit && prev.iter().min().is_some_and(|&m| m > limit) {
            return None;
        }
        std::mem::swap(&mut prev2, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    let d = prev[b.len()];
    (d <= limit).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    named_enum! {
        /// A test enum.
        #[derive(Default)]
        pub enum Fruit: "fruit" {
            /// An apple.
            #[default]
            Apple = "apple",
            /// A blood orange.
            BloodOrange = "blood-orange",
        }
    }

    #[test]
    fn names_round_trip_and_errors_list_them() {
        for f in Fruit::ALL {
            assert_eq!(f.name().parse::<Fruit>().unwrap(), f);
            assert_eq!(f.to_string(), f.name());
        }
        assert_eq!(Fruit::NAMES, &["apple", "blood-orange"]);
        assert_eq!(Fruit::default(), Fruit::Apple);
        let e = "aple".parse::<Fruit>().unwrap_err().to_string();
        assert_eq!(e, "unknown fruit 'aple' (expected one of apple, blood-orange); did you mean 'apple'?");
        let e = "kiwi".parse::<Fruit>().unwrap_err().to_string();
        assert!(!e.contains("did you mean"), "{e}");
        let v: Fruit = toml::from_str::<toml::Table>("f = \"blood-orange\"").unwrap()["f"].clone().try_into().unwrap();
        assert_eq!(v, Fruit::BloodOrange);
    }

    /// The optimal-string-alignment distance, written plainly (the reference).
    fn reference_distance(a: &str, b: &str) -> usize {
        let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
        let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
        for (i, row) in d.iter_mut().enumerate() {
            row[0] = i;
        }
        for (j, cell) in d[0].iter_mut().enumerate() {
            *cell = j;
        }
        for i in 1..=a.len() {
            for j in 1..=b.len() {
                let cost = usize::from(a[i - 1] != b[j - 1]);
                d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
                }
            }
        }
        d[a.len()][b.len()]
    }

    proptest::proptest! {
        #[test]
        fn bounded_distances_stop_early_and_agree(a in "[abc_]{0,12}", b in "[abc_]{0,12}", limit in 0usize..14) {
            let d = reference_distance(&a, &b);
            proptest::prop_assert_eq!(edit_distance(&a, &b), d);
            proptest::prop_assert_eq!(edit_distance_within(&a, &b, limit), (d <= limit).then_some(d));
        }
    }

    #[test]
    fn edit_distances() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("widht", "width"), 1, "a swap is one edit");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
        assert_eq!(did_you_mean("widht", ["height", "width"]), "; did you mean 'width'?");
        assert_eq!(did_you_mean("zzzzz", ["height", "width"]), "");
    }
}
