//! The quantiles the confidence intervals use: the standard normal's by Wichura's AS241
//! (PPND16, "The percentage points of the normal distribution", Applied Statistics 37(3),
//! 1988; relative error about 1e-16), and Student's t from it by the Cornish-Fisher
//! expansion of Abramowitz, Stegun, "Handbook of mathematical functions", 26.7.5 (absolute
//! error below 1e-4 from 10 degrees of freedom, below 1e-7 from 100).

/// The standard normal quantile `z_p` (`P(Z <= z_p) = p`), `p` in (0, 1); NaN outside.
pub fn normal(p: f64) -> f64 {
    if p.is_nan() || p <= 0.0 || p >= 1.0 {
        return f64::NAN;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * poly(&A, r) / poly(&B, r);
    }
    let r = (-(p.min(1.0 - p)).ln()).sqrt();
    let z = if r <= 5.0 {
        let r = r - 1.6;
        poly(&C, r) / poly(&D, r)
    } else {
        let r = r - 5.0;
        poly(&E, r) / poly(&F, r)
    };
    if q < 0.0 {
        -z
    } else {
        z
    }
}

/// Student's t quantile with `dof` degrees of freedom (> 0), `p` in (0, 1).
pub fn student_t(p: f64, dof: f64) -> f64 {
    let x = normal(p);
    let (x2, n) = (x * x, dof);
    let g1 = (x2 + 1.0) * x / 4.0;
    let g2 = ((5.0 * x2 + 16.0) * x2 + 3.0) * x / 96.0;
    let g3 = (((3.0 * x2 + 19.0) * x2 + 17.0) * x2 - 15.0) * x / 384.0;
    let g4 = ((((79.0 * x2 + 776.0) * x2 + 1482.0) * x2 - 1920.0) * x2 - 945.0) * x / 92160.0;
    x + g1 / n + g2 / (n * n) + g3 / n.powi(3) + g4 / n.powi(4)
}

/// `c[0] + c[1] x + ...` by Horner's rule.
fn poly(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

#[allow(clippy::excessive_precision)] // AS241's digits, as published.
const A: [f64; 8] = [
    3.387_132_872_796_366_608,
    1.331_416_678_917_843_774_5e2,
    1.971_590_950_306_551_442_7e3,
    1.373_169_376_550_946_112_5e4,
    4.592_195_393_154_987_145_7e4,
    6.726_577_092_700_870_085_3e4,
    3.343_057_558_358_812_810_5e4,
    2.509_080_928_730_122_672_7e3,
];
#[allow(clippy::excessive_precision)] // AS241's digits, as published.
const B: [f64; 8] = [
    1.0,
    4.231_333_070_160_091_125_2e1,
    6.871_870_074_920_579_083e2,
    5.394_196_021_424_751_107_7e3,
    2.121_379_430_158_659_586_7e4,
    3.930_789_580_009_271_061e4,
    2.872_908_573_572_194_267_4e4,
    5.226_495_278_852_854_561e3,
];
#[allow(clippy::excessive_precision)] // AS241's digits, as published.
const C: [f64; 8] = [
    1.423_437_110_749_683_577_34,
    4.630_337_846_156_545_295_9,
    5.769_497_221_460_691_405_5,
    3.647_848_324_763_204_605_04,
    1.270_458_252_452_368_382_58,
    2.417_807_251_774_506_117_7e-1,
    2.272_384_498_926_918_458_33e-2,
    7.745_450_142_783_414_076_4e-4,
];
#[allow(clippy::excessive_precision)] // AS241's digits, as published.
const D: [f64; 8] = [
    1.0,
    2.053_191_626_637_758_821_87,
    1.676_384_830_183_803_849_4,
    6.897_673_349_851_000_045_5e-1,
    1.481_039_764_274_800_745_9e-1,
    1.519_866_656_361_645_719_66e-2,
    5.475_938_084_995_344_946e-4,
    1.050_750_071_644_416_843_24e-9,
];
#[allow(clippy::excessive_precision)] // AS241's digits, as published.
const E: [f64; 8] = [
    6.657_904_643_501_103_777_2,
    5.463_784_911_164_114_369_9,
    1.784_826_539_917_291_335_8,
    2.965_605_718_285_048_912_3e-1,
    2.653_218_952_657_612_309_3e-2,
    1.242_660_947_388_078_438_6e-3,
    2.711_555_568_743_487_578_15e-5,
    2.010_334_399_292_288_132_65e-7,
];
#[allow(clippy::excessive_precision)] // AS241's digits, as published.
const F: [f64; 8] = [
    1.0,
    5.998_322_065_558_879_376_9e-1,
    1.369_298_809_227_358_053_1e-1,
    1.487_536_129_085_061_485_25e-2,
    7.868_691_311_456_132_591e-4,
    1.846_318_317_510_054_681_8e-5,
    1.421_511_758_316_445_888_7e-7,
    2.044_263_103_389_939_785_64e-15,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_the_tables() {
        // Normal: Abramowitz, Stegun table 26.5 (10 digits; 15 from Python's statistics.NormalDist).
        for (p, z) in [
            (0.975, 1.959_963_984_540_054),
            (0.995, 2.575_829_303_548_901),
            (0.9, 1.281_551_565_544_601),
            (0.5, 0.0),
            (1e-10, -6.361_340_902_404_056),
            (0.999_999, 4.753_424_308_817_089),
        ] {
            assert!((normal(p) - z).abs() < 1e-13 * (1.0 + z.abs()), "{p}");
        }
        assert!(normal(0.0).is_nan() && normal(1.0).is_nan());
        // Student's t: Abramowitz, Stegun table 26.10.
        for (p, dof, t, tol) in [
            (0.975, 10.0, 2.228_138_852, 1e-4),
            (0.975, 30.0, 2.042_272_456, 1e-6),
            (0.95, 20.0, 1.724_718_243, 1e-5),
            (0.975, 120.0, 1.979_930_405, 1e-8),
        ] {
            assert!(
                (student_t(p, dof) - t).abs() < tol,
                "{p} {dof}: {}",
                student_t(p, dof)
            );
        }
    }
}
