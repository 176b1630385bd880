//! Explicit Runge-Kutta 8(5,3) of Dormand & Prince with 7th-order dense output: Hairer's
//! code DOP853 (Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd
//! ed., Springer 1993), as a `Tableau` for the shared driver ([`super::driver`]).
//!
//! - 12 stages, the last one at the step's end; the derivative at the new solution (FSAL)
//!   is evaluated only for a step that passes the error test, as in Hairer's code: 11 new
//!   evaluations per attempted step, one more per accepted one.
//! - Error estimate combining the 5th- and the 3rd-order embedded solutions,
//!   `err = |h| err5^2 / sqrt(N (err5^2 + 0.01 err3^2))` (`Estimate::Combined`).
//! - Step control `h_new = h / clamp(err^(1/8) / 0.9, 1/6, 1/0.333)` (Hairer's DOP853
//!   defaults: safety 0.9, fac1 0.333, fac2 6.0, beta 0, i.e. no Lund stabilization);
//!   initial step from Hairer's HINIT with order 8.
//! - Dense output: the 7th-order continuous extension, which needs three more stages
//!   (k14..k16). They are evaluated only on accepted steps with an output time strictly
//!   inside the step (an output exactly at the step's end is the step's result).
//!
//! Coefficients copied with all their digits from Hairer's Fortran code `dop853.f` (version
//! of April 25, 1996, as shipped in SciPy: `scipy/integrate/dop/dop853.f`) and checked
//! against SciPy's `scipy/integrate/_ivp/dop853_coefficients.py`. The tests check the row
//! sums and quadrature conditions, the local orders 9 (solution) and 8 (dense output) on a
//! nonlinear problem; `tests/pinned_rk.rs` pins the steps, evaluation counts, final states
//! and dense-output samples bit for bit to a gfortran build of that Fortran code.
//!
//! Caveat: the dense output's error is not part of the error estimate, and is one order
//! lower than the step's local error; on long steps (the 7th-order method takes steps of
//! seconds on the slow paper cases) samples between the step ends can be much less
//! accurate than the step ends themselves. `Options::h_max` bounds that if needed.

// The coefficients keep every digit of Hairer's code, more than an f64 holds: that makes
// them checkable against the source digit by digit (the compiler rounds them correctly).
#![allow(clippy::excessive_precision)]

use super::tableau::{Control, Dense, Estimate, Node, OneTerm, Stage, Tableau};

// Nodes.
const C2: f64 = 0.526001519587677318785587544488e-01;
const C3: f64 = 0.789002279381515978178381316732e-01;
const C4: f64 = 0.118350341907227396726757197510e+00;
const C5: f64 = 0.281649658092772603273242802490e+00;
const C6: f64 = 0.333333333333333333333333333333e+00;
const C7: f64 = 0.25e+00;
const C8: f64 = 0.307692307692307692307692307692e+00;
const C9: f64 = 0.651282051282051282051282051282e+00;
const C10: f64 = 0.6e+00;
const C11: f64 = 0.857142857142857142857142857142e+00;
const C14: f64 = 0.1e+00;
const C15: f64 = 0.2e+00;
const C16: f64 = 0.777777777777777777777777777778e+00;

// Weights of the 8th-order solution (stage 12 is at t + h; b2..b5 are zero).
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566e0;
const B7: f64 = 1.89151789931450038304281599044e0;
const B8: f64 = -5.8012039600105847814672114227e0;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;

// 3rd-order embedded weights (on k1, k9, k12).
const BHH1: f64 = 0.244094488188976377952755905512e+00;
const BHH2: f64 = 0.733846688281611857341361741547e+00;
const BHH3: f64 = 0.220588235294117647058823529412e-01;

// 5th-order error coefficients.
const ER1: f64 = 0.1312004499419488073250102996e-01;
const ER6: f64 = -0.1225156446376204440720569753e+01;
const ER7: f64 = -0.4957589496572501915214079952e+00;
const ER8: f64 = 0.1664377182454986536961530415e+01;
const ER9: f64 = -0.3503288487499736816886487290e+00;
const ER10: f64 = 0.3341791187130174790297318841e+00;
const ER11: f64 = 0.8192320648511571246570742613e-01;
const ER12: f64 = -0.2235530786388629525884427845e-01;

// Runge-Kutta matrix.
const A21: f64 = 5.26001519587677318785587544488e-2;
const A31: f64 = 1.97250569845378994544595329183e-2;
const A32: f64 = 5.91751709536136983633785987549e-2;
const A41: f64 = 2.95875854768068491816892993775e-2;
const A43: f64 = 8.87627564304205475450678981324e-2;
const A51: f64 = 2.41365134159266685502369798665e-1;
const A53: f64 = -8.84549479328286085344864962717e-1;
const A54: f64 = 9.24834003261792003115737966543e-1;
const A61: f64 = 3.7037037037037037037037037037e-2;
const A64: f64 = 1.70828608729473871279604482173e-1;
const A65: f64 = 1.25467687566822425016691814123e-1;
const A71: f64 = 3.7109375e-2;
const A74: f64 = 1.70252211019544039314978060272e-1;
const A75: f64 = 6.02165389804559606850219397283e-2;
const A76: f64 = -1.7578125e-2;
const A81: f64 = 3.70920001185047927108779319836e-2;
const A84: f64 = 1.70383925712239993810214054705e-1;
const A85: f64 = 1.07262030446373284651809199168e-1;
const A86: f64 = -1.53194377486244017527936158236e-2;
const A87: f64 = 8.27378916381402288758473766002e-3;
const A91: f64 = 6.24110958716075717114429577812e-1;
const A94: f64 = -3.36089262944694129406857109825e0;
const A95: f64 = -8.68219346841726006818189891453e-1;
const A96: f64 = 2.75920996994467083049415600797e1;
const A97: f64 = 2.01540675504778934086186788979e1;
const A98: f64 = -4.34898841810699588477366255144e1;
const A101: f64 = 4.77662536438264365890433908527e-1;
const A104: f64 = -2.48811461997166764192642586468e0;
const A105: f64 = -5.90290826836842996371446475743e-1;
const A106: f64 = 2.12300514481811942347288949897e1;
const A107: f64 = 1.52792336328824235832596922938e1;
const A108: f64 = -3.32882109689848629194453265587e1;
const A109: f64 = -2.03312017085086261358222928593e-2;
const A111: f64 = -9.3714243008598732571704021658e-1;
const A114: f64 = 5.18637242884406370830023853209e0;
const A115: f64 = 1.09143734899672957818500254654e0;
const A116: f64 = -8.14978701074692612513997267357e0;
const A117: f64 = -1.85200656599969598641566180701e1;
const A118: f64 = 2.27394870993505042818970056734e1;
const A119: f64 = 2.49360555267965238987089396762e0;
const A1110: f64 = -3.0467644718982195003823669022e0;
const A121: f64 = 2.27331014751653820792359768449e0;
const A124: f64 = -1.05344954667372501984066689879e1;
const A125: f64 = -2.00087205822486249909675718444e0;
const A126: f64 = -1.79589318631187989172765950534e1;
const A127: f64 = 2.79488845294199600508499808837e1;
const A128: f64 = -2.85899827713502369474065508674e0;
const A129: f64 = -8.87285693353062954433549289258e0;
const A1210: f64 = 1.23605671757943030647266201528e1;
const A1211: f64 = 6.43392746015763530355970484046e-1;

// The three extra stages of the dense output (stage 13 = derivative at the new solution).
const A141: f64 = 5.61675022830479523392909219681e-2;
const A147: f64 = 2.53500210216624811088794765333e-1;
const A148: f64 = -2.46239037470802489917441475441e-1;
const A149: f64 = -1.24191423263816360469010140626e-1;
const A1410: f64 = 1.5329179827876569731206322685e-1;
const A1411: f64 = 8.20105229563468988491666602057e-3;
const A1412: f64 = 7.56789766054569976138603589584e-3;
const A1413: f64 = -8.298e-3;
const A151: f64 = 3.18346481635021405060768473261e-2;
const A156: f64 = 2.83009096723667755288322961402e-2;
const A157: f64 = 5.35419883074385676223797384372e-2;
const A158: f64 = -5.49237485713909884646569340306e-2;
const A1511: f64 = -1.08347328697249322858509316994e-4;
const A1512: f64 = 3.82571090835658412954920192323e-4;
const A1513: f64 = -3.40465008687404560802977114492e-4;
const A1514: f64 = 1.41312443674632500278074618366e-1;
const A161: f64 = -4.28896301583791923408573538692e-1;
const A166: f64 = -4.69762141536116384314449447206e0;
const A167: f64 = 7.68342119606259904184240953878e0;
const A168: f64 = 4.06898981839711007970213554331e0;
const A169: f64 = 3.56727187455281109270669543021e-1;
const A1613: f64 = -1.39902416515901462129418009734e-3;
const A1614: f64 = 2.9475147891527723389556272149e0;
const A1615: f64 = -9.15095847217987001081870187138e0;

// Dense output (coefficients of the 4th..7th interpolation polynomials' terms).
const D41: f64 = -0.84289382761090128651353491142e+01;
const D46: f64 = 0.56671495351937776962531783590e+00;
const D47: f64 = -0.30689499459498916912797304727e+01;
const D48: f64 = 0.23846676565120698287728149680e+01;
const D49: f64 = 0.21170345824450282767155149946e+01;
const D410: f64 = -0.87139158377797299206789907490e+00;
const D411: f64 = 0.22404374302607882758541771650e+01;
const D412: f64 = 0.63157877876946881815570249290e+00;
const D413: f64 = -0.88990336451333310820698117400e-01;
const D414: f64 = 0.18148505520854727256656404962e+02;
const D415: f64 = -0.91946323924783554000451984436e+01;
const D416: f64 = -0.44360363875948939664310572000e+01;
const D51: f64 = 0.10427508642579134603413151009e+02;
const D56: f64 = 0.24228349177525818288430175319e+03;
const D57: f64 = 0.16520045171727028198505394887e+03;
const D58: f64 = -0.37454675472269020279518312152e+03;
const D59: f64 = -0.22113666853125306036270938578e+02;
const D510: f64 = 0.77334326684722638389603898808e+01;
const D511: f64 = -0.30674084731089398182061213626e+02;
const D512: f64 = -0.93321305264302278729567221706e+01;
const D513: f64 = 0.15697238121770843886131091075e+02;
const D514: f64 = -0.31139403219565177677282850411e+02;
const D515: f64 = -0.93529243588444783865713862664e+01;
const D516: f64 = 0.35816841486394083752465898540e+02;
const D61: f64 = 0.19985053242002433820987653617e+02;
const D66: f64 = -0.38703730874935176555105901742e+03;
const D67: f64 = -0.18917813819516756882830838328e+03;
const D68: f64 = 0.52780815920542364900561016686e+03;
const D69: f64 = -0.11573902539959630126141871134e+02;
const D610: f64 = 0.68812326946963000169666922661e+01;
const D611: f64 = -0.10006050966910838403183860980e+01;
const D612: f64 = 0.77771377980534432092869265740e+00;
const D613: f64 = -0.27782057523535084065932004339e+01;
const D614: f64 = -0.60196695231264120758267380846e+02;
const D615: f64 = 0.84320405506677161018159903784e+02;
const D616: f64 = 0.11992291136182789328035130030e+02;
const D71: f64 = -0.25693933462703749003312586129e+02;
const D76: f64 = -0.15418974869023643374053993627e+03;
const D77: f64 = -0.23152937917604549567536039109e+03;
const D78: f64 = 0.35763911791061412378285349910e+03;
const D79: f64 = 0.93405324183624310003907691704e+02;
const D710: f64 = -0.37458323136451633156875139351e+02;
const D711: f64 = 0.10409964950896230045147246184e+03;
const D712: f64 = 0.29840293426660503123344363579e+02;
const D713: f64 = -0.43533456590011143754432175058e+02;
const D714: f64 = 0.96324553959188282948394950600e+02;
const D715: f64 = -0.39177261675615439165231486172e+02;
const D716: f64 = -0.14972683625798562581422125276e+03;

// Step control (Hairer's DOP853 defaults).
const SAFE: f64 = 0.9;
const FAC1: f64 = 0.333; // h may shrink to 0.333 h ...
const FAC2: f64 = 6.0; // ... and grow at most sixfold per step
const BETA: f64 = 0.0; // no Lund stabilization

/// DOP853 (indices: `k[0]` = k1 ... `k[11]` = k12, `k[12]` = k13 the FSAL stage,
/// `k[13..16]` = k14..k16 the dense-output stages). A table of coefficients.
pub(crate) const TABLEAU: Tableau = Tableau {
    order: 8,
    stages: &[
        Stage {
            node: Node::At(C2),
            a: &[(0, A21)],
        },
        Stage {
            node: Node::At(C3),
            a: &[(0, A31), (1, A32)],
        },
        Stage {
            node: Node::At(C4),
            a: &[(0, A41), (2, A43)],
        },
        Stage {
            node: Node::At(C5),
            a: &[(0, A51), (2, A53), (3, A54)],
        },
        Stage {
            node: Node::At(C6),
            a: &[(0, A61), (3, A64), (4, A65)],
        },
        Stage {
            node: Node::At(C7),
            a: &[(0, A71), (3, A74), (4, A75), (5, A76)],
        },
        Stage {
            node: Node::At(C8),
            a: &[(0, A81), (3, A84), (4, A85), (5, A86), (6, A87)],
        },
        Stage {
            node: Node::At(C9),
            a: &[(0, A91), (3, A94), (4, A95), (5, A96), (6, A97), (7, A98)],
        },
        Stage {
            node: Node::At(C10),
            a: &[
                (0, A101),
                (3, A104),
                (4, A105),
                (5, A106),
                (6, A107),
                (7, A108),
                (8, A109),
            ],
        },
        Stage {
            node: Node::At(C11),
            a: &[
                (0, A111),
                (3, A114),
                (4, A115),
                (5, A116),
                (6, A117),
                (7, A118),
                (8, A119),
                (9, A1110),
            ],
        },
        Stage {
            node: Node::End,
            a: &[
                (0, A121),
                (3, A124),
                (4, A125),
                (5, A126),
                (6, A127),
                (7, A128),
                (8, A129),
                (9, A1210),
                (10, A1211),
            ],
        },
    ],
    b: &[
        (0, B1),
        (5, B6),
        (6, B7),
        (7, B8),
        (8, B9),
        (9, B10),
        (10, B11),
        (11, B12),
    ],
    estimate: Estimate::Combined {
        e5: &[
            (0, ER1),
            (5, ER6),
            (6, ER7),
            (7, ER8),
            (8, ER9),
            (9, ER10),
            (10, ER11),
            (11, ER12),
        ],
        bhh: &[(0, BHH1), (8, BHH2), (11, BHH3)],
    },
    dense: Dense {
        stages: &[
            Stage {
                node: Node::At(C14),
                a: &[
                    (0, A141),
                    (6, A147),
                    (7, A148),
                    (8, A149),
                    (9, A1410),
                    (10, A1411),
                    (11, A1412),
                    (12, A1413),
                ],
            },
            Stage {
                node: Node::At(C15),
                a: &[
                    (0, A151),
                    (5, A156),
                    (6, A157),
                    (7, A158),
                    (10, A1511),
                    (11, A1512),
                    (12, A1513),
                    (13, A1514),
                ],
            },
            Stage {
                node: Node::At(C16),
                a: &[
                    (0, A161),
                    (5, A166),
                    (6, A167),
                    (7, A168),
                    (8, A169),
                    (12, A1613),
                    (13, A1614),
                    (14, A1615),
                ],
            },
        ],
        rows: &[
            &[
                (0, D41),
                (5, D46),
                (6, D47),
                (7, D48),
                (8, D49),
                (9, D410),
                (10, D411),
                (11, D412),
                (12, D413),
                (13, D414),
                (14, D415),
                (15, D416),
            ],
            &[
                (0, D51),
                (5, D56),
                (6, D57),
                (7, D58),
                (8, D59),
                (9, D510),
                (10, D511),
                (11, D512),
                (12, D513),
                (13, D514),
                (14, D515),
                (15, D516),
            ],
            &[
                (0, D61),
                (5, D66),
                (6, D67),
                (7, D68),
                (8, D69),
                (9, D610),
                (10, D611),
                (11, D612),
                (12, D613),
                (13, D614),
                (14, D615),
                (15, D616),
            ],
            &[
                (0, D71),
                (5, D76),
                (6, D77),
                (7, D78),
                (8, D79),
                (9, D710),
                (10, D711),
                (11, D712),
                (12, D713),
                (13, D714),
                (14, D715),
                (15, D716),
            ],
        ],
    },
    control: Control {
        safe: SAFE,
        shrink: 1.0 / FAC1,
        grow: 1.0 / FAC2,
        beta: BETA,
        expo1: 1.0 / 8.0 - BETA * 0.2,
    },
    one_term: OneTerm::Combined,
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::testing::{Kepler, Run, kepler_exact, kepler0, osc_max_error, slope};
    use crate::{Integrator, Method, OdeSystem, Options, Sampled};
    use nalgebra::{SVector, Vector2};

    /// DOP853 with `opts` (whatever its method).
    fn dop853(opts: Options) -> Options {
        Options {
            method: Method::Dop853,
            ..opts
        }
    }

    fn run(rtol: f64, t_end: f64, outs: &[f64]) -> Run {
        crate::common::testing::run(Method::Dop853, rtol, t_end, outs)
    }

    fn osc_error(t: f64, y: &Vector2<f64>) -> f64 {
        ((y[0] - t.cos()).powi(2) + (y[1] + t.sin()).powi(2)).sqrt()
    }

    #[test]
    fn coefficients_satisfy_order_conditions() {
        // Rows of the Runge-Kutta matrix (stage 13 = the 8th-order weights, at c = 1).
        let rows: [(f64, &[f64]); 15] = [
            (C2, &[A21]),
            (C3, &[A31, A32]),
            (C4, &[A41, A43]),
            (C5, &[A51, A53, A54]),
            (C6, &[A61, A64, A65]),
            (C7, &[A71, A74, A75, A76]),
            (C8, &[A81, A84, A85, A86, A87]),
            (C9, &[A91, A94, A95, A96, A97, A98]),
            (C10, &[A101, A104, A105, A106, A107, A108, A109]),
            (C11, &[A111, A114, A115, A116, A117, A118, A119, A1110]),
            (
                1.0,
                &[A121, A124, A125, A126, A127, A128, A129, A1210, A1211],
            ),
            (1.0, &[B1, B6, B7, B8, B9, B10, B11, B12]),
            (C14, &[A141, A147, A148, A149, A1410, A1411, A1412, A1413]),
            (C15, &[A151, A156, A157, A158, A1511, A1512, A1513, A1514]),
            (C16, &[A161, A166, A167, A168, A169, A1613, A1614, A1615]),
        ];
        for (c, a) in rows {
            let sum: f64 = a.iter().sum();
            assert!((sum - c).abs() < 1e-14, "row sum {sum} != c = {c}");
        }
        // Quadrature conditions sum b_i c_i^(k-1) = 1/k up to order 8.
        let bc = [
            (B1, 0.0),
            (B6, C6),
            (B7, C7),
            (B8, C8),
            (B9, C9),
            (B10, C10),
            (B11, C11),
            (B12, 1.0),
        ];
        for k in 1..=8 {
            let q: f64 = bc.iter().map(|(b, c)| b * c.powi(k - 1)).sum();
            assert!((q - 1.0 / k as f64).abs() < 1e-14, "order {k}: {q}");
        }
        // The 3rd-order embedded weights on (k1, k9, k12): order 3 quadrature.
        for k in 1..=3 {
            let q = BHH1 * 0f64.powi(k - 1) + BHH2 * C9.powi(k - 1) + BHH3;
            assert!((q - 1.0 / k as f64).abs() < 1e-14, "bhh order {k}: {q}");
        }
        // The 5th-order error coefficients are differences of two order-5 weight sets.
        let ec = [
            (ER1, 0.0),
            (ER6, C6),
            (ER7, C7),
            (ER8, C8),
            (ER9, C9),
            (ER10, C10),
            (ER11, C11),
            (ER12, 1.0),
        ];
        for k in 1..=5 {
            let q: f64 = ec.iter().map(|(e, c)| e * c.powi(k - 1)).sum();
            assert!(q.abs() < 1e-13, "error coefficients, order {k}: {q}");
        }
    }

    #[test]
    fn order_of_convergence() {
        // Error vs accepted steps falls with slope about -8 in log-log (eighth-order
        // method); a long interval so the start-up steps do not dominate.
        let t_end = 100.0;
        let mut ln_n = Vec::new();
        let mut ln_e = Vec::new();
        let mut ln_tol = Vec::new();
        for k in 5..=11 {
            let tol = 10f64.powi(-k);
            let (y, _, st) = run(tol, t_end, &[]);
            ln_n.push((st.accepted as f64).ln());
            ln_e.push(osc_error(t_end, &y).ln());
            ln_tol.push(tol.ln());
        }
        let slope_steps = slope(&ln_n, &ln_e);
        assert!(
            (-9.0..=-7.3).contains(&slope_steps),
            "error vs steps slope {slope_steps}"
        );
        // Tolerance proportionality: the error is proportional to the tolerance.
        let slope_tol = slope(&ln_tol, &ln_e);
        assert!(
            (0.9..=1.1).contains(&slope_tol),
            "error vs tol slope {slope_tol}"
        );
    }

    /// Errors of one step of size `h` of the Kepler orbit from periapsis: at the step's end
    /// and the largest at 9 interior output times.
    fn kepler_one_step(h: f64) -> (f64, f64) {
        let o = dop853(Options {
            rtol: 1e-2,
            atol: 1e-2,
            h_init: Some(h),
            ..Options::default()
        });
        let outs: Vec<f64> = (1..10).map(|k| k as f64 * h / 10.0).collect();
        let mut dense = 0.0f64;
        let mut run = Integrator::new(0.0, kepler0(), o);
        let obs = Sampled::new(&outs[..], |t, y| {
            dense = dense.max((y - kepler_exact(t)).norm())
        });
        let y = run.advance_to(&mut Kepler, h, obs).unwrap();
        let st = run.stats();
        assert_eq!((st.accepted, st.rejected), (1, 0), "h = {h}");
        // k1, HINIT not called (h_init given), 11 stages + FSAL, 3 dense stages.
        assert_eq!(st.evaluations, 1 + 12 + 3);
        ((y - kepler_exact(h)).norm(), dense)
    }

    #[test]
    fn local_errors_have_orders_nine_and_eight() {
        // Halving h divides the local error of the solution by about 2^9 and that of the
        // 7th-order continuous extension by about 2^8 (a nonlinear system, so the
        // conditions of all trees matter, not just the quadrature ones). Measured log2
        // ratios: 8.34, 8.81 (h 0.2 -> 0.1 -> 0.05) and 7.92, 7.98 (0.1 -> 0.05 -> 0.025);
        // the solution's error at h = 0.025 (2e-15) is too close to rounding to use.
        let e: Vec<(f64, f64)> = [0.2, 0.1, 0.05, 0.025]
            .into_iter()
            .map(kepler_one_step)
            .collect();
        for w in e[..3].windows(2) {
            let p = (w[0].0 / w[1].0).log2();
            assert!((8.0..=9.8).contains(&p), "solution: {p} ({e:?})");
        }
        for w in e[1..].windows(2) {
            let p = (w[0].1 / w[1].1).log2();
            assert!((7.5..=8.5).contains(&p), "dense output: {p} ({e:?})");
        }
    }

    #[test]
    fn dense_output_is_accurate() {
        let outs: Vec<f64> = (0..=200).map(|k| k as f64 * 0.05).collect();
        for tol in [1e-6, 1e-10] {
            let (_, samples, st) = run(tol, 10.0, &outs);
            assert_eq!(samples.len(), outs.len());
            assert!(samples.iter().zip(&outs).all(|(s, t)| s.0 == *t));
            // Far fewer steps than outputs: the samples really come from interpolation.
            assert!(st.accepted < outs.len() / 4, "{st:?}");
            // As accurate as the steps themselves (global error about 2 tol).
            for (t, y) in samples {
                let e = osc_max_error(t, &y);
                assert!(e < 3.0 * tol, "tol {tol} t={t} err {e}");
            }
        }
    }

    #[test]
    fn dense_output_exact_for_degree_seven() {
        // y' = 7 t^6: the steps and the 7th-order interpolant reproduce y = t^7 up to
        // rounding (a 4th-order interpolant would be off by far more).
        struct Poly;
        impl OdeSystem<1> for Poly {
            fn rhs(&mut self, t: f64, _y: &SVector<f64, 1>) -> SVector<f64, 1> {
                SVector::<f64, 1>::new(7.0 * t.powi(6))
            }
        }
        let outs: Vec<f64> = (0..=40).map(|k| k as f64 * 0.05).collect();
        let mut worst = 0.0f64;
        // Explicit: the step-count check below is for these, not for the defaults.
        let o = dop853(Options {
            rtol: 1e-8,
            atol: 1e-10,
            ..Options::default()
        });
        let mut run = Integrator::new(0.0, SVector::<f64, 1>::new(0.0), o);
        let obs = Sampled::new(&outs[..], |t, y: &SVector<f64, 1>| {
            worst = worst.max((y[0] - t.powi(7)).abs() / t.powi(7).max(1.0))
        });
        run.advance_to(&mut Poly, 2.0, obs).unwrap();
        let st = run.stats();
        assert!(st.accepted < outs.len() / 2, "{st:?}");
        assert!(worst < 1e-13, "relative error {worst:e} {st:?}");
    }

    #[test]
    fn evaluations_are_counted() {
        // 2 to start (k1, HINIT), 11 per attempted step, 1 more (FSAL) per accepted step,
        // 3 per accepted step with an output strictly inside it; none for an output
        // exactly at a step's end.
        let t_end = 6.0 * std::f64::consts::PI;
        let outs: Vec<f64> = (0..=188).map(|k| k as f64 * 0.1).chain([t_end]).collect();
        let o = dop853(Options {
            rtol: 1e-9,
            atol: 1e-12,
            ..Options::default()
        });
        let mut steps = vec![0.0];
        let mut n_out = 0;
        let mut run = Integrator::new(0.0, kepler0(), o);
        let obs = Sampled::new(&outs[..], |_, _| n_out += 1).on_step(|t| steps.push(t));
        run.advance_to(&mut Kepler, t_end, obs).unwrap();
        let st = run.stats();
        assert_eq!(n_out, outs.len());
        assert!(st.rejected > 0, "{st:?}");
        let dense_steps = steps
            .windows(2)
            .filter(|w| outs.iter().any(|&t| w[0] < t && t < w[1]))
            .count();
        assert!(dense_steps > 0 && dense_steps < st.accepted);
        assert_eq!(
            st.evaluations,
            2 + 12 * st.accepted + 11 * st.rejected + 3 * dense_steps,
            "{st:?}, {dense_steps} steps with dense output"
        );
    }

    #[test]
    fn agrees_with_dopri5_on_kepler_orbit() {
        // Three periods at rtol 1e-12 / atol 1e-14, sampled every 0.1 by both dense outputs.
        let t_end = 6.0 * std::f64::consts::PI;
        let outs: Vec<f64> = (0..=188).map(|k| k as f64 * 0.1).chain([t_end]).collect();
        let o = dop853(Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..Options::default()
        });
        let mut a = Vec::new();
        let mut b = Vec::new();
        let o5 = Options {
            method: Method::Dopri5,
            ..o
        };
        let (mut ra, mut rb) = (
            Integrator::new(0.0, kepler0(), o5),
            Integrator::new(0.0, kepler0(), o),
        );
        let ya = ra
            .advance_to(
                &mut Kepler,
                t_end,
                Sampled::new(&outs[..], |_, y| a.push(*y)),
            )
            .unwrap();
        let yb = rb
            .advance_to(
                &mut Kepler,
                t_end,
                Sampled::new(&outs[..], |_, y| b.push(*y)),
            )
            .unwrap();
        let (sa, sb) = (ra.stats(), rb.stats());
        assert_eq!((a.len(), b.len()), (outs.len(), outs.len()));
        let diff = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max);
        let exact_b = b
            .iter()
            .zip(&outs)
            .map(|(y, &t)| (y - kepler_exact(t)).amax())
            .fold(0.0, f64::max);
        // Measured: difference 3.7e-10, DOP853 vs exact 1.3e-10 (DOPRI5 2.4e-10).
        assert!(diff < 1e-9, "DOPRI5 vs DOP853 {diff:e}");
        assert!(exact_b < 5e-10, "DOP853 vs exact {exact_b:e}");
        assert!((ya - kepler0()).amax() < 1e-9 && (yb - kepler0()).amax() < 1e-9);
        // The point of DOP853: far fewer evaluations at tight tolerances.
        assert!(3 * sb.evaluations < sa.evaluations, "{sa:?} vs {sb:?}");
    }

    #[test]
    fn non_finite_dense_stage_retried() {
        // NaN only at the dense-output stage times c14 = 0.1 and c15 = 0.2 of a step
        // [0, h]: the step is retried smaller, and the outputs stay finite.
        struct NanAtDense {
            h: f64,
            hits: usize,
        }
        impl OdeSystem<1> for NanAtDense {
            fn rhs(&mut self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
                if t == C14 * self.h || t == C15 * self.h {
                    self.hits += 1;
                    SVector::<f64, 1>::new(f64::NAN)
                } else {
                    -y
                }
            }
        }
        let h = 0.5;
        let o = dop853(Options {
            h_init: Some(h),
            ..Options::default()
        });
        let mut outs = Vec::new();
        let mut sys = NanAtDense { h, hits: 0 };
        let mut run = Integrator::new(0.0, SVector::<f64, 1>::new(1.0), o);
        let obs = Sampled::new(&[0.25, 0.75][..], |t, y: &SVector<f64, 1>| {
            outs.push((t, y[0]))
        });
        let y = run.advance_to(&mut sys, 1.0, obs).unwrap();
        let st = run.stats();
        // The first step passed the error test, then met the NaNs at its dense-output
        // stages (k14, k15; the retried step of h / 10 meets one more at its end).
        assert_eq!(sys.hits, 3);
        assert!(st.rejected >= 1, "{st:?}");
        assert_eq!(outs.len(), 2);
        for (t, v) in outs {
            assert!((v - (-t).exp()).abs() < 1e-8, "t = {t}: {v}");
        }
        assert!((y[0] - (-1f64).exp()).abs() < 1e-8);
    }
}
