//! The sampling warps against their densities: chi-square goodness-of-fit tests (as pbrt-v4's
//! `Chi2Test` in `src/pbrt/bsdfs_test.cpp` and Mitsuba 3's `ChiSquareTest` do), plus checks
//! that each density integrates to 1, each inverse round-trips, and each output lies in its
//! domain.
//!
//! How a chi-square test here works: the target domain is split into bins (directions: a
//! θ × φ grid over the warp's range of θ; the disk: an r × φ grid; the triangle: a grid over
//! the barycentric plane, whose hypotenuse runs along bin diagonals), the expected count of
//! each bin is N times the density integrated over the bin by nested adaptive Simpson
//! quadrature, N = 10⁶ samples are drawn through the warp from the Sobol sampler and from the
//! independent random sampler, bins expecting fewer than 5 samples are pooled, and the
//! statistic's p-value Q(dof/2, χ²/2) (the regularized upper incomplete gamma function,
//! implemented below) must exceed α/m with α = 10⁻³ and m = [`CHI2_TESTS`] (Bonferroni).
//! Sobol points are more uniform than random ones, so their statistic is small and their
//! p-values close to 1; the random sampler's p-values are uniform on (0, 1) when the warp is
//! right.
//!

use lambert::math::{Vec2, Vec3};
use lambert::sampling::sobol::Sampler;
use lambert::sampling::warp;

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Samples per chi-square test.
const N: u32 = 1_000_000;
/// The family-wise significance level.
const ALPHA: f64 = 1e-3;
/// The number of chi-square tests that must pass: 11 warp cases × 2 samplers.
const CHI2_TESTS: f64 = 22.0;
/// Bins expecting fewer samples than this are pooled (the usual rule of thumb for the
/// chi-square approximation).
const MIN_EXPECTED: f64 = 5.0;
/// The render seed and pixel the samples are drawn for.
const SEED: u64 = 0x1234_5678;
const PIXEL: [u32; 2] = [7, 11];

// -------------------------------------------------------------------------------------------
// The warps under test
// -------------------------------------------------------------------------------------------

/// A density of directions.
type DirectionPdf = Box<dyn Fn(Vec3) -> f32>;

/// A warp to directions, binned over θ ∈ [0, theta_max] and φ ∈ [0, 2π).
struct Directions {
    warp: Box<dyn Fn(Vec2) -> Vec3>,
    pdf: DirectionPdf,
    inverse: Box<dyn Fn(Vec3) -> Vec2>,
    /// The largest polar angle of the warp's domain.
    theta_max: f64,
}

/// A warp to points of the plane.
struct Points {
    warp: Box<dyn Fn(Vec2) -> Vec2>,
    pdf: Box<dyn Fn(Vec2) -> f32>,
    inverse: Box<dyn Fn(Vec2) -> Vec2>,
    /// Whether the coordinates are polar (r, φ) (the disk) rather than Cartesian in [0, 1]².
    polar: bool,
    /// Whether a point lies in the domain (with rounding slack).
    inside: fn(Vec2) -> bool,
}

enum Warp {
    Directions(Directions),
    Points(Points),
}

/// Cosine of the cap half-angle for the two cap cases: a small cap and one wider than a
/// hemisphere.
const CAP_SMALL: f32 = 0.8;
const CAP_WIDE: f32 = -0.3;
/// Exponents of the glossy lobes: a broad and a narrow lobe.
const BROAD: f32 = 3.0;
const NARROW: f32 = 40.0;

fn directions(
    warp: impl Fn(Vec2) -> Vec3 + 'static,
    pdf: impl Fn(Vec3) -> f32 + 'static,
    inverse: impl Fn(Vec3) -> Vec2 + 'static,
    theta_max: f64,
) -> Warp {
    Warp::Directions(Directions { warp: Box::new(warp), pdf: Box::new(pdf), inverse: Box::new(inverse), theta_max })
}

fn cap_theta(cos_max: f32) -> f64 {
    f64::from(cos_max).acos()
}

/// The warp cases by name.
fn case(name: &str) -> Warp {
    match name {
        "disk" => Warp::Points(Points {
            warp: Box::new(warp::disk),
            pdf: Box::new(warp::disk_pdf),
            inverse: Box::new(warp::disk_inverse),
            polar: true,
            inside: |p| p.length() <= 1.0 + 1e-6,
        }),
        "triangle" => Warp::Points(Points {
            warp: Box::new(warp::triangle),
            pdf: Box::new(warp::triangle_pdf),
            inverse: Box::new(warp::triangle_inverse),
            polar: false,
            inside: |b| b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6,
        }),
        "sphere" => directions(warp::sphere, warp::sphere_pdf, warp::sphere_inverse, PI),
        "hemisphere" => directions(warp::hemisphere, warp::hemisphere_pdf, warp::hemisphere_inverse, FRAC_PI_2),
        "cosine_hemisphere" => {
            directions(warp::cosine_hemisphere, warp::cosine_hemisphere_pdf, warp::cosine_hemisphere_inverse, FRAC_PI_2)
        }
        "cap_small" => directions(
            |u| warp::cap(u, CAP_SMALL),
            |d| warp::cap_pdf(d, CAP_SMALL),
            |d| warp::cap_inverse(d, CAP_SMALL),
            cap_theta(CAP_SMALL),
        ),
        "cap_wide" => directions(
            |u| warp::cap(u, CAP_WIDE),
            |d| warp::cap_pdf(d, CAP_WIDE),
            |d| warp::cap_inverse(d, CAP_WIDE),
            cap_theta(CAP_WIDE),
        ),
        "phong_broad" => directions(
            |u| warp::phong(u, BROAD),
            |d| warp::phong_pdf(d, BROAD),
            |d| warp::phong_inverse(d, BROAD),
            FRAC_PI_2,
        ),
        "phong_narrow" => directions(
            |u| warp::phong(u, NARROW),
            |d| warp::phong_pdf(d, NARROW),
            |d| warp::phong_inverse(d, NARROW),
            FRAC_PI_2,
        ),
        "blinn_phong_broad" => directions(
            |u| warp::blinn_phong_half(u, BROAD),
            |d| warp::blinn_phong_half_pdf(d, BROAD),
            |d| warp::blinn_phong_half_inverse(d, BROAD),
            FRAC_PI_2,
        ),
        "blinn_phong_narrow" => directions(
            |u| warp::blinn_phong_half(u, NARROW),
            |d| warp::blinn_phong_half_pdf(d, NARROW),
            |d| warp::blinn_phong_half_inverse(d, NARROW),
            FRAC_PI_2,
        ),
        other => panic!("no warp case {other}"),
    }
}

const CASES: [&str; 11] = [
    "disk",
    "triangle",
    "sphere",
    "hemisphere",
    "cosine_hemisphere",
    "cap_small",
    "cap_wide",
    "phong_broad",
    "phong_narrow",
    "blinn_phong_broad",
    "blinn_phong_narrow",
];

// -------------------------------------------------------------------------------------------
// Binning: every warp as a density over a rectangle of coordinates (s, t)
// -------------------------------------------------------------------------------------------

/// A warp seen as samples and a density over a grid of the rectangle [s0, s1] × [t0, t1].
struct Binned {
    /// The coordinates (s, t) of the warped image of a unit square point.
    coords: Box<dyn Fn(Vec2) -> (f64, f64)>,
    /// The density with respect to ds dt (including the Jacobian: sin θ or r).
    density: Box<dyn Fn(f64, f64) -> f64>,
    bounds: [f64; 4],
    bins: [usize; 2],
}

/// The azimuth of (x, y) in [0, 2π).
fn azimuth(x: f32, y: f32) -> f64 {
    let phi = f64::from(y).atan2(f64::from(x));
    if phi < 0.0 {
        phi + TAU
    } else {
        phi
    }
}

fn direction(theta: f64, phi: f64) -> Vec3 {
    Vec3::new((theta.sin() * phi.cos()) as f32, (theta.sin() * phi.sin()) as f32, theta.cos() as f32)
}

/// Bins `w` as the chi-square test does; `pdf_override` replaces the warp's density (to check
/// that a wrong density fails). Directions: (θ, φ) with density p(ω) sin θ over 32 × 64 bins;
/// the disk: (r, φ) with density p r over 32 × 64 bins; the triangle: (b₀, b₁) over 40 × 40.
fn binned(w: Warp, pdf_override: Option<DirectionPdf>) -> Binned {
    match w {
        Warp::Directions(d) => {
            let pdf = pdf_override.unwrap_or(d.pdf);
            let warp = d.warp;
            Binned {
                coords: Box::new(move |u| {
                    let v = warp(u);
                    (f64::from(v.z).clamp(-1.0, 1.0).acos(), azimuth(v.x, v.y))
                }),
                density: Box::new(move |theta, phi| f64::from(pdf(direction(theta, phi))) * theta.sin()),
                bounds: [0.0, d.theta_max, 0.0, TAU],
                bins: [32, 64],
            }
        }
        Warp::Points(p) => {
            assert!(pdf_override.is_none(), "density overrides are for directions");
            let (warp, pdf) = (p.warp, p.pdf);
            if p.polar {
                Binned {
                    coords: Box::new(move |u| {
                        let v = warp(u);
                        (f64::from(v.length()), azimuth(v.x, v.y))
                    }),
                    density: Box::new(move |r, phi| {
                        f64::from(pdf(Vec2::new((r * phi.cos()) as f32, (r * phi.sin()) as f32))) * r
                    }),
                    bounds: [0.0, 1.0, 0.0, TAU],
                    bins: [32, 64],
                }
            } else {
                Binned {
                    coords: Box::new(move |u| {
                        let v = warp(u);
                        (f64::from(v.x), f64::from(v.y))
                    }),
                    density: Box::new(move |x, y| f64::from(pdf(Vec2::new(x as f32, y as f32)))),
                    bounds: [0.0, 1.0, 0.0, 1.0],
                    bins: [40, 40],
                }
            }
        }
    }
}

// -------------------------------------------------------------------------------------------
// Quadrature
// -------------------------------------------------------------------------------------------

/// Adaptive Simpson quadrature of f over [a, b] to absolute tolerance `eps`: always refines
/// two levels (so a feature between the first five points is not missed), at most
/// `max_depth` levels.
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, eps: f64, max_depth: u32) -> f64 {
    const MIN_DEPTH: u32 = 2;
    /// One level: `seg` is [a, b, f(a), f((a+b)/2), f(b), the Simpson estimate, tolerance].
    fn step(f: &dyn Fn(f64) -> f64, seg: [f64; 7], depth: u32, max_depth: u32) -> f64 {
        let [a, b, fa, fm, fb, whole, eps] = seg;
        let m = 0.5 * (a + b);
        let (flm, frm) = (f(0.5 * (a + m)), f(0.5 * (m + b)));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        let delta = left + right - whole;
        if depth >= max_depth || (depth >= MIN_DEPTH && delta.abs() <= 15.0 * eps) {
            left + right + delta / 15.0
        } else {
            step(f, [a, m, fa, flm, fm, left, 0.5 * eps], depth + 1, max_depth)
                + step(f, [m, b, fm, frm, fb, right, 0.5 * eps], depth + 1, max_depth)
        }
    }
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    step(f, [a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), eps], 0, max_depth)
}

/// ∫∫ f(s, t) over [s0, s1] × [t0, t1] by nested adaptive Simpson. The inner integrals may
/// refine deeply (a step of the triangle's density crosses a bin); the outer one is capped
/// lower, because the inner integrals' own errors would otherwise keep it refining: the bins'
/// densities are smooth or piecewise linear in s.
fn integrate_2d(f: &dyn Fn(f64, f64) -> f64, [s0, s1, t0, t1]: [f64; 4], eps: f64) -> f64 {
    let inner_eps = 1e-3 * eps / (s1 - s0).max(1e-300);
    simpson(&|s| simpson(&|t| f(s, t), t0, t1, inner_eps, 40), s0, s1, eps, 12)
}

/// The integral of the density over every bin, row-major in s.
fn bin_integrals(b: &Binned) -> Vec<f64> {
    let [s0, s1, t0, t1] = b.bounds;
    let [ns, nt] = b.bins;
    let (ds, dt) = ((s1 - s0) / ns as f64, (t1 - t0) / nt as f64);
    let mut out = Vec::with_capacity(ns * nt);
    for i in 0..ns {
        for j in 0..nt {
            let cell = [s0 + i as f64 * ds, s0 + (i + 1) as f64 * ds, t0 + j as f64 * dt, t0 + (j + 1) as f64 * dt];
            out.push(integrate_2d(&*b.density, cell, 1e-10));
        }
    }
    out
}

// -------------------------------------------------------------------------------------------
// The chi-square test
// -------------------------------------------------------------------------------------------

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms: about 15 digits).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularized upper incomplete gamma function Q(a, x) = Γ(a, x)/Γ(a): by its series for
/// x < a + 1 and by Lentz's continued fraction otherwise (Numerical Recipes, `gammq`).
fn gamma_q(a: f64, x: f64) -> f64 {
    assert!(a > 0.0 && x >= 0.0);
    if x == 0.0 {
        return 1.0;
    }
    let log_prefactor = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        // P(a, x) = e^−x x^a / Γ(a + 1) Σ xⁿ / ((a + 1) ⋯ (a + n)).
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        1.0 - sum * log_prefactor.exp()
    } else {
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-15 {
                break;
            }
        }
        log_prefactor.exp() * h
    }
}

/// The chi-square statistic's p-value for observed against expected counts, pooling bins
/// that expect fewer than [`MIN_EXPECTED`] (in order of increasing expectation, as pbrt-v4
/// does). A sample in a bin that expects none gives p = 0.
fn chi2_p_value(observed: &[f64], expected: &[f64]) -> (f64, f64, usize) {
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut pooled_obs, mut pooled_exp) = (0.0, 0.0);
    let (mut chi2, mut cells) = (0.0, 0usize);
    for i in order {
        let (o, e) = (observed[i], expected[i]);
        if e <= 0.0 {
            if o > 0.0 {
                return (0.0, f64::INFINITY, 0);
            }
        } else if e < MIN_EXPECTED || (pooled_exp > 0.0 && pooled_exp < MIN_EXPECTED) {
            pooled_obs += o;
            pooled_exp += e;
        } else {
            chi2 += (o - e) * (o - e) / e;
            cells += 1;
        }
    }
    if pooled_exp > 0.0 {
        chi2 += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        cells += 1;
    }
    let dof = cells.saturating_sub(1).max(1);
    (gamma_q(dof as f64 / 2.0, chi2 / 2.0), chi2, dof)
}

/// Draws N samples of `sampler` through the binned warp and returns the p-value.
fn chi2_test(b: &Binned, expected: &[f64], sampler: Sampler) -> f64 {
    let [s0, s1, t0, t1] = b.bounds;
    let [ns, nt] = b.bins;
    let mut observed = vec![0.0; ns * nt];
    let mut outside = 0;
    // Coordinates within this of an edge (rounding of f32 warps) go to the edge bin.
    const SLACK: f64 = 1e-5;
    let bin = |x: f64, lo: f64, hi: f64, n: usize| -> Option<usize> {
        let f = (x - lo) / (hi - lo);
        (-SLACK..=1.0 + SLACK).contains(&f).then(|| ((f * n as f64).max(0.0) as usize).min(n - 1))
    };
    for i in 0..N {
        let u = sampler.sample_2d(SEED, PIXEL, i, 0);
        let (s, t) = (b.coords)(u);
        match (bin(s, s0, s1, ns), bin(t, t0, t1, nt)) {
            (Some(a), Some(c)) => observed[a * nt + c] += 1.0,
            _ => outside += 1,
        }
    }
    assert_eq!(outside, 0, "{sampler:?}: samples outside the binned domain");
    let (p, chi2, dof) = chi2_p_value(&observed, expected);
    println!("    {sampler:?}: chi2 = {chi2:.1}, dof = {dof}, p = {p:.4}");
    p
}

/// The chi-square test of one warp case with both samplers.
fn chi2_case(name: &str) {
    let b = binned(case(name), None);
    let integrals = bin_integrals(&b);
    let total: f64 = integrals.iter().sum();
    assert!((total - 1.0).abs() < 1e-4, "{name}: the binned density integrates to {total}");
    let expected: Vec<f64> = integrals.iter().map(|v| v * f64::from(N)).collect();
    println!("{name}:");
    for sampler in [Sampler::Sobol, Sampler::Random] {
        let p = chi2_test(&b, &expected, sampler);
        assert!(p > ALPHA / CHI2_TESTS, "{name} with {sampler:?}: p = {p} below {}", ALPHA / CHI2_TESTS);
    }
}

#[test]
fn chi2_disk() {
    chi2_case("disk");
}

#[test]
fn chi2_triangle() {
    chi2_case("triangle");
}

#[test]
fn chi2_sphere() {
    chi2_case("sphere");
}

#[test]
fn chi2_hemisphere() {
    chi2_case("hemisphere");
}

#[test]
fn chi2_cosine_hemisphere() {
    chi2_case("cosine_hemisphere");
}

#[test]
fn chi2_caps() {
    chi2_case("cap_small");
    chi2_case("cap_wide");
}

#[test]
fn chi2_phong() {
    chi2_case("phong_broad");
    chi2_case("phong_narrow");
}

#[test]
fn chi2_blinn_phong() {
    chi2_case("blinn_phong_broad");
    chi2_case("blinn_phong_narrow");
}

/// The test has power: cosine-weighted samples tested against the uniform hemisphere's
/// density fail it, and so do Phong samples against the density of the next exponent (the
/// size of a normalization slip such as n+1 for n+2).
#[test]
fn chi2_rejects_a_wrong_pdf() {
    let wrong: [(&str, DirectionPdf); 2] = [
        ("cosine_hemisphere", Box::new(warp::hemisphere_pdf)),
        ("phong_broad", Box::new(|d| warp::phong_pdf(d, BROAD + 1.0))),
    ];
    for (name, pdf) in wrong {
        let b = binned(case(name), Some(pdf));
        let expected: Vec<f64> = bin_integrals(&b).iter().map(|v| v * f64::from(N)).collect();
        println!("{name} against a wrong density:");
        for sampler in [Sampler::Sobol, Sampler::Random] {
            let p = chi2_test(&b, &expected, sampler);
            assert!(p < ALPHA / CHI2_TESTS, "{name} with {sampler:?} passed against a wrong density: p = {p}");
        }
    }
}

// -------------------------------------------------------------------------------------------
// Densities, domains, inverses
// -------------------------------------------------------------------------------------------

/// Each density integrates to 1 over its domain (a coarser grid than the chi-square tests',
/// whose bins align with the domain's edges, so no quadrature straddles a jump), and is 0
/// outside it: directions beyond θ_max, points beyond the disk's rim or the hypotenuse.
#[test]
fn pdfs_integrate_to_one_and_vanish_outside() {
    for name in CASES {
        let mut b = binned(case(name), None);
        b.bins = [8, 8];
        let total: f64 = bin_integrals(&b).iter().sum();
        assert!((total - 1.0).abs() < 1e-5, "{name}: the density integrates to {total}");
        match case(name) {
            Warp::Directions(d) => {
                for i in 0..1_000 {
                    let r = Sampler::Random.sample_2d(3, [0, 0], i, 0);
                    let theta = d.theta_max + 1e-4 + f64::from(r.x) * (PI - d.theta_max);
                    if theta < PI {
                        let v = direction(theta, f64::from(r.y) * TAU);
                        assert_eq!((d.pdf)(v), 0.0, "{name}: density at {v}, beyond θ_max");
                    }
                }
            }
            Warp::Points(p) => {
                for i in 0..1_000 {
                    let r = 4.0 * Sampler::Random.sample_2d(3, [0, 0], i, 0) - Vec2::splat(2.0);
                    let outside = if p.polar {
                        r.length() > 1.0 + 1e-4
                    } else {
                        r.x < -1e-4 || r.y < -1e-4 || r.x + r.y > 1.0 + 1e-4
                    };
                    if outside {
                        assert_eq!((p.pdf)(r), 0.0, "{name}: density at {r}, outside the domain");
                    }
                }
            }
        }
    }
}

/// Unit square points for the domain and round-trip checks: the corners and edges (u = 1
/// included, which the warps tolerate), and random points.
fn test_points() -> Vec<Vec2> {
    let edges = [0.0, 1e-7, 0.5, 1.0 - 1e-7, 1.0 - f32::EPSILON / 2.0, 1.0];
    let mut pts: Vec<Vec2> = edges.iter().flat_map(|&x| edges.iter().map(move |&y| Vec2::new(x, y))).collect();
    pts.extend((0..20_000).map(|i| Sampler::Random.sample_2d(99, [0, 0], i, 0)));
    pts
}

#[test]
fn outputs_lie_in_their_domains_and_directions_are_unit() {
    for name in CASES {
        match case(name) {
            Warp::Directions(d) => {
                let cos_min = (d.theta_max.cos() as f32) - 1e-6;
                for u in test_points() {
                    let v = (d.warp)(u);
                    assert!(v.is_finite(), "{name}({u}) = {v}");
                    assert!((v.length() - 1.0).abs() < 1e-5, "{name}({u}) = {v} is not unit");
                    assert!(v.z >= cos_min, "{name}({u}) = {v} is outside θ ≤ {}", d.theta_max);
                    // The lobes vanish at the horizon, and a narrow lobe's density underflows
                    // f32 well above it.
                    let vanishes = v.z <= 1e-6 || name.contains("narrow");
                    assert!((d.pdf)(v) > 0.0 || vanishes, "{name}({u}) = {v} has density 0");
                }
            }
            Warp::Points(p) => {
                for u in test_points() {
                    let v = (p.warp)(u);
                    assert!(v.is_finite() && (p.inside)(v), "{name}({u}) = {v} is outside the domain");
                    assert!((p.pdf)(v) > 0.0 || u.cmpeq(Vec2::ONE).any(), "{name}({u}) = {v} has density 0");
                }
            }
        }
    }
}

/// The distance between two unit square points, with the azimuthal coordinate u₁ of the
/// direction warps taken on the circle (φ = 0 and 2π are one direction).
fn square_distance(a: Vec2, b: Vec2, azimuthal: bool) -> f32 {
    let dx = (a.x - b.x).abs();
    let mut dy = (a.y - b.y).abs();
    if azimuthal {
        dy = dy.min(1.0 - dy);
    }
    dx.max(dy)
}

#[test]
fn inverses_round_trip() {
    // f32 warps lose a few ulps in the trigonometry and up to (n + 2) ulps in the lobes'
    // powers; 1e-4 is far below any bin of the chi-square tests.
    const TOLERANCE: f32 = 1e-4;
    for name in CASES {
        let w = case(name);
        for u in test_points() {
            // The boundary u = 1 is not in the square, and at the poles (sin θ = 0) or the
            // disk's centre the azimuth is undefined.
            if u.cmpeq(Vec2::ONE).any() || u.x < 1e-6 || u.x > 1.0 - 1e-6 {
                continue;
            }
            let (back, azimuthal) = match &w {
                Warp::Directions(d) => ((d.inverse)((d.warp)(u)), true),
                Warp::Points(p) => ((p.inverse)((p.warp)(u)), false),
            };
            assert!((0.0..1.0).contains(&back.x) && (0.0..1.0).contains(&back.y), "{name}: inverse {back} of {u}");
            let err = square_distance(back, u, azimuthal);
            assert!(err < TOLERANCE, "{name}: {u} → inverse {back} (error {err})");
        }
        // The other way round for the warps onto a domain (every domain point has a square
        // point): directions and points built from (s, t) go to the square and back.
        for i in 0..2_000 {
            let r = Sampler::Random.sample_2d(7, [1, 1], i, 0);
            match &w {
                Warp::Directions(d) => {
                    let theta = f64::from(r.x).max(1e-3) * d.theta_max;
                    let v = direction(theta.min(d.theta_max - 1e-4), f64::from(r.y) * TAU);
                    // Where a narrow lobe's density underflows (cos⁴¹ θ below f32's range), its
                    // inverse does too; such directions are never sampled.
                    if (d.pdf)(v) < 1e-6 {
                        continue;
                    }
                    let again = (d.warp)((d.inverse)(v));
                    assert!(again.distance(v) < 1e-4, "{name}: {v} → {again}");
                }
                Warp::Points(p) => {
                    let v = if p.polar {
                        Vec2::from_angle(r.y * std::f32::consts::TAU) * r.x.sqrt()
                    } else {
                        let t = warp::triangle(r); // any point of the triangle
                        Vec2::new(t.x, t.y)
                    };
                    let again = (p.warp)((p.inverse)(v));
                    assert!(again.distance(v) < 1e-4, "{name}: {v} → {again}");
                }
            }
        }
    }
}

/// The frame carries the warps' local +z lobes to any normal.
#[test]
fn frame_carries_the_cosine_lobe_to_the_normal() {
    let n = Vec3::new(-0.3, 0.4, -0.866).normalize();
    let frame = warp::Frame::from_normal(n);
    let mut mean_cos = 0.0f64;
    let count = 10_000;
    for i in 0..count {
        let d = frame.world_from_local(warp::cosine_hemisphere(Sampler::Sobol.sample_2d(1, [0, 0], i, 0)));
        assert!(d.dot(n) >= -1e-6 && (d.length() - 1.0).abs() < 1e-5);
        mean_cos += f64::from(d.dot(n));
    }
    // E[cos θ] under cos θ/π is 2/3.
    assert!((mean_cos / f64::from(count) - 2.0 / 3.0).abs() < 1e-3, "{}", mean_cos / f64::from(count));
}

/// The incomplete gamma function against closed forms: Q(1, x) = e^−x, Q(1/2, x) =
/// erfc(√x), and Q(k, x) = e^−x Σ_{i<k} xⁱ/i! for integer k.
#[test]
fn incomplete_gamma_matches_closed_forms() {
    for x in [0.01, 0.5, 1.0, 3.0, 10.0, 50.0] {
        assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-12, "Q(1, {x})");
        let mut sum = 0.0;
        let mut term = 1.0;
        for i in 0..5 {
            if i > 0 {
                term *= x / i as f64;
            }
            sum += term;
        }
        let q5 = (-x).exp() * sum;
        assert!((gamma_q(5.0, x) - q5).abs() < 1e-12 * q5.max(1.0), "Q(5, {x}) = {} vs {q5}", gamma_q(5.0, x));
    }
    // erfc(1) = 0.157299207050285..., erfc(2) = 0.004677734981047...
    assert!((gamma_q(0.5, 1.0) - 0.157_299_207_050_285_1).abs() < 1e-12);
    assert!((gamma_q(0.5, 4.0) - 0.004_677_734_981_047_266).abs() < 1e-13);
    // A chi-square of dof 1000 at its mean has p ≈ 0.49 (the median lies just below the mean).
    let p = gamma_q(500.0, 500.0);
    assert!((0.48..0.5).contains(&p), "{p}");
}
