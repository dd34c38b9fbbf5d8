//! Dormand–Prince 8(5,3) (Hairer's DOP853): 12 stages, the right-hand side at the new point
//! reused as the first stage of the next step, the combined 5th/3rd-order error estimate of
//! Hairer's code, PI step-size control and the 7th-order dense output (3 extra stages).
//!
//! Coefficients transcribed digit for digit from scipy's
//! `scipy/integrate/_ivp/dop853_coefficients.py` (itself taken from E. Hairer's `dop853.f`,
//! version of 2004, <http://www.unige.ch/~hairer/software.html>). References: E. Hairer,
//! S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993,
//! Sect. II.5 and II.10; J. R. Dormand, P. J. Prince, J. Comput. Appl. Math. 6 (1980) 19–26.
//!
//! Stage numbering below is 0-based: stages 0..=11 form the method, stage 12 is f at the new
//! point (the FSAL stage, also used by the dense output), stages 13..=15 are the extra stages of
//! the dense output.

// The coefficients are kept with all the digits of the source, for checking against it.
#![allow(clippy::excessive_precision)]

use super::{Core, DenseStep, OdeSystem, PiController, SolverError, Stepper, Tolerances, error_weights, sum_sq};
use crate::model::State;

/// Number of stages of the method proper.
const N_STAGES: usize = 12;
/// Stages including f(t + h, y1) and the three extra stages of the dense output.
const N_STAGES_EXT: usize = 16;

/// Nodes c_i (the systems are autonomous, so only the tests use them, to check the matrix).
#[cfg_attr(not(test), allow(dead_code))]
const C: [f64; N_STAGES_EXT] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778,
];

/// The Runge–Kutta matrix, row by row, as the non-zero entries (j, a_ij). Row 12 is the
/// 8th-order weights b_j (stage 12 is evaluated at the new solution).
#[rustfmt::skip]
const A: [&[(usize, f64)]; N_STAGES_EXT] = [
    &[],
    &[(0, 5.26001519587677318785587544488e-2)],
    &[(0, 1.97250569845378994544595329183e-2), (1, 5.91751709536136983633785987549e-2)],
    &[(0, 2.95875854768068491816892993775e-2), (2, 8.87627564304205475450678981324e-2)],
    &[(0, 2.41365134159266685502369798665e-1), (2, -8.84549479328286085344864962717e-1),
      (3, 9.24834003261792003115737966543e-1)],
    &[(0, 3.7037037037037037037037037037e-2), (3, 1.70828608729473871279604482173e-1),
      (4, 1.25467687566822425016691814123e-1)],
    &[(0, 3.7109375e-2), (3, 1.70252211019544039314978060272e-1),
      (4, 6.02165389804559606850219397283e-2), (5, -1.7578125e-2)],
    &[(0, 3.70920001185047927108779319836e-2), (3, 1.70383925712239993810214054705e-1),
      (4, 1.07262030446373284651809199168e-1), (5, -1.53194377486244017527936158236e-2),
      (6, 8.27378916381402288758473766002e-3)],
    &[(0, 6.24110958716075717114429577812e-1), (3, -3.36089262944694129406857109825),
      (4, -8.68219346841726006818189891453e-1), (5, 2.75920996994467083049415600797e1),
      (6, 2.01540675504778934086186788979e1), (7, -4.34898841810699588477366255144e1)],
    &[(0, 4.77662536438264365890433908527e-1), (3, -2.48811461997166764192642586468),
      (4, -5.90290826836842996371446475743e-1), (5, 2.12300514481811942347288949897e1),
      (6, 1.52792336328824235832596922938e1), (7, -3.32882109689848629194453265587e1),
      (8, -2.03312017085086261358222928593e-2)],
    &[(0, -9.3714243008598732571704021658e-1), (3, 5.18637242884406370830023853209),
      (4, 1.09143734899672957818500254654), (5, -8.14978701074692612513997267357),
      (6, -1.85200656599969598641566180701e1), (7, 2.27394870993505042818970056734e1),
      (8, 2.49360555267965238987089396762), (9, -3.0467644718982195003823669022)],
    &[(0, 2.27331014751653820792359768449), (3, -1.05344954667372501984066689879e1),
      (4, -2.00087205822486249909675718444), (5, -1.79589318631187989172765950534e1),
      (6, 2.79488845294199600508499808837e1), (7, -2.85899827713502369474065508674),
      (8, -8.87285693353062954433549289258), (9, 1.23605671757943030647266201528e1),
      (10, 6.43392746015763530355970484046e-1)],
    // b_j (8th order)
    &[(0, 5.42937341165687622380535766363e-2), (5, 4.45031289275240888144113950566),
      (6, 1.89151789931450038304281599044), (7, -5.8012039600105847814672114227),
      (8, 3.1116436695781989440891606237e-1), (9, -1.52160949662516078556178806805e-1),
      (10, 2.01365400804030348374776537501e-1), (11, 4.47106157277725905176885569043e-2)],
    // extra stages of the dense output
    &[(0, 5.61675022830479523392909219681e-2), (6, 2.53500210216624811088794765333e-1),
      (7, -2.46239037470802489917441475441e-1), (8, -1.24191423263816360469010140626e-1),
      (9, 1.5329179827876569731206322685e-1), (10, 8.20105229563468988491666602057e-3),
      (11, 7.56789766054569976138603589584e-3), (12, -8.298e-3)],
    &[(0, 3.18346481635021405060768473261e-2), (5, 2.83009096723667755288322961402e-2),
      (6, 5.35419883074385676223797384372e-2), (7, -5.49237485713909884646569340306e-2),
      (10, -1.08347328697249322858509316994e-4), (11, 3.82571090835658412954920192323e-4),
      (12, -3.40465008687404560802977114492e-4), (13, 1.41312443674632500278074618366e-1)],
    &[(0, -4.28896301583791923408573538692e-1), (5, -4.69762141536116384314449447206),
      (6, 7.68342119606259904184240953878), (7, 4.06898981839711007970213554331),
      (8, 3.56727187455281109270669543021e-1), (12, -1.39902416515901462129418009734e-3),
      (13, 2.9475147891527723389556272149), (14, -9.15095847217987001081870187138)],
];

/// Hairer's bhh1, bhh2, bhh3: the 3rd-order weights on stages 0, 8 and 11; the 3rd-order error
/// estimate is Σ b_j k_j − (bhh1 k_0 + bhh2 k_8 + bhh3 k_11).
const BHH1: f64 = 0.244094488188976377952755905512;
const BHH2: f64 = 0.733846688281611857341361741547;
const BHH3: f64 = 0.220588235294117647058823529412e-1;

/// Hairer's er1, er6, …, er12: the 5th-order error estimate Σ e_j k_j (0-based stages).
#[rustfmt::skip]
const E5: [(usize, f64); 8] = [
    (0, 0.1312004499419488073250102996e-1),
    (5, -0.1225156446376204440720569753e1),
    (6, -0.4957589496572501915214079952),
    (7, 0.1664377182454986536961530415e1),
    (8, -0.3503288487499736816886487290),
    (9, 0.3341791187130174790297318841),
    (10, 0.8192320648511571246570742613e-1),
    (11, -0.2235530786388629525884427845e-1),
];

/// Hairer's d4j, d5j, d6j, d7j: the last four dense-output coefficient vectors,
/// rcont_{5+m} = h Σ_j D[m][j] k_j, over stages 0, 5..=15.
#[rustfmt::skip]
const D: [[(usize, f64); 12]; 4] = [
    [(0, -0.84289382761090128651353491142e1), (5, 0.56671495351937776962531783590),
     (6, -0.30689499459498916912797304727e1), (7, 0.23846676565120698287728149680e1),
     (8, 0.21170345824450282767155149946e1), (9, -0.87139158377797299206789907490),
     (10, 0.22404374302607882758541771650e1), (11, 0.63157877876946881815570249290),
     (12, -0.88990336451333310820698117400e-1), (13, 0.18148505520854727256656404962e2),
     (14, -0.91946323924783554000451984436e1), (15, -0.44360363875948939664310572000e1)],
    [(0, 0.10427508642579134603413151009e2), (5, 0.24228349177525818288430175319e3),
     (6, 0.16520045171727028198505394887e3), (7, -0.37454675472269020279518312152e3),
     (8, -0.22113666853125306036270938578e2), (9, 0.77334326684722638389603898808e1),
     (10, -0.30674084731089398182061213626e2), (11, -0.93321305264302278729567221706e1),
     (12, 0.15697238121770843886131091075e2), (13, -0.31139403219565177677282850411e2),
     (14, -0.93529243588444783865713862664e1), (15, 0.35816841486394083752465898540e2)],
    [(0, 0.19985053242002433820987653617e2), (5, -0.38703730874935176555105901742e3),
     (6, -0.18917813819516756882830838328e3), (7, 0.52780815920542364900561016686e3),
     (8, -0.11573902539959630126141871134e2), (9, 0.68812326946963000169666922661e1),
     (10, -0.10006050966910838403183860980e1), (11, 0.77771377980534432092869265740),
     (12, -0.27782057523535084065932004339e1), (13, -0.60196695231264120758267380846e2),
     (14, 0.84320405506677161018159903784e2), (15, 0.11992291136182789328035130030e2)],
    [(0, -0.25693933462703749003312586129e2), (5, -0.15418974869023643374053993627e3),
     (6, -0.23152937917604549567536039109e3), (7, 0.35763911791061412378285349910e3),
     (8, 0.93405324183624310003907691704e2), (9, -0.37458323136451633156875139351e2),
     (10, 0.10409964950896230045147246184e3), (11, 0.29840293426660503123344363579e2),
     (12, -0.43533456590011143754432175058e2), (13, 0.96324553959188282948394950600e2),
     (14, -0.39177261675615439165231486172e2), (15, -0.14972683625798562581422125276e3)],
];

/// Σ_j coef_j k_j over a sparse coefficient list.
#[inline(always)]
fn combine(coefs: &[(usize, f64)], k: &[State; N_STAGES_EXT]) -> State {
    let mut acc = State::zeros();
    for &(j, a) in coefs {
        acc += k[j] * a;
    }
    acc
}

/// The argument y + h Σ_j a_j k_j of a stage, the newest stage (the row's last) added last: each
/// stage waits for the one before, and this way one multiply and one add stand between them, the
/// sum of the older stages formed while the newest is evaluated.
#[inline(always)]
fn stage_argument(y: &State, h: f64, coefs: &[(usize, f64)], k: &[State; N_STAGES_EXT]) -> State {
    let (&(newest, a), older) = coefs.split_last().expect("a stage after the first");
    let mut acc = *y;
    for &(j, b) in older {
        acc += k[j] * (h * b);
    }
    acc + k[newest] * (h * a)
}

#[inline]
fn all_finite(v: &State) -> bool {
    v.as_slice().iter().all(|x| x.is_finite())
}

/// Hairer's rcont1..rcont8 of a step from y to y1 of size h with stages k.
#[inline]
fn dense_coefficients(y: &State, y1: &State, h: f64, k: &[State; N_STAGES_EXT]) -> [State; 8] {
    let ydiff = y1 - y;
    let bspl = k[0] * h - ydiff;
    [
        *y,
        ydiff,
        bspl,
        ydiff - k[N_STAGES] * h - bspl,
        combine(&D[0], k) * h,
        combine(&D[1], k) * h,
        combine(&D[2], k) * h,
        combine(&D[3], k) * h,
    ]
}

/// contd8 of dop853.f: the dense output at the fraction s of the step.
#[inline]
fn contd8(r: &[State; 8], s: f64) -> State {
    contd8_split(&r[1], r, s)
}

/// [`contd8`] with `ydiff` as `r[1]` (the coefficients' `r[1]` unused).
#[inline]
pub(super) fn contd8_split(ydiff: &State, r: &[State; 8], s: f64) -> State {
    let s1 = 1.0 - s;
    let conpar = r[4] + (r[5] + (r[6] + r[7] * s) * s1) * s;
    r[0] + (ydiff + (r[2] + (r[3] + conpar * s1) * s) * s1) * s
}

/// [`contd8`] and its derivative with respect to s, by carrying the derivative through each
/// factor of the nested form.
fn contd8_with_rate(r: &[State; 8], s: f64) -> (State, State) {
    let s1 = 1.0 - s;
    // Each level is v = a + b·x with x = s or s1 (dx/ds = 1 or −1).
    let level = |a: &State, (b, db): (State, State), x: f64, dx: f64| (a + b * x, db * x + b * dx);
    let mut v = (r[7], State::zeros());
    for (i, (x, dx)) in
        [(6, (s, 1.0)), (5, (s1, -1.0)), (4, (s, 1.0)), (3, (s1, -1.0)), (2, (s, 1.0)), (1, (s1, -1.0)), (0, (s, 1.0))]
    {
        v = level(&r[i], v, x, dx);
    }
    v
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dop853 {
    core: Core,
    ctrl: PiController,
    /// Dense output coefficients of the last accepted step (Hairer's rcont1..rcont8).
    rcont: [State; 8],
}

impl Stepper for Dop853 {
    const ORDER: u32 = 8;

    fn new(tol: Tolerances) -> Self {
        let z = State::zeros();
        Dop853 { core: Core::new(tol), ctrl: PiController::new(7), rcont: [z; 8] }
    }

    core_access!();

    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.core.start(sys, t, y);
        self.ctrl.reset();
        let z = State::zeros();
        self.rcont = [y, z, z, z, z, z, z, z];
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        loop {
            let (h, clipped) = self.core.attempt(t_limit)?;
            let y = self.core.at.y;
            let mut k = [State::zeros(); N_STAGES_EXT];
            k[0] = self.core.f;
            // Each stage by its number written out: every row of coefficients is then a constant,
            // and its sum unrolls with fixed indices (a loop over the stages kept the rows'
            // indices and lengths at run time, a fifth of the step's instructions).
            macro_rules! stages {
                ($($i:literal)*) => { $( k[$i] = sys.rhs(&stage_argument(&y, h, A[$i], &k)); )* };
            }
            stages!(1 2 3 4 5 6 7 8 9 10 11);
            let incr = combine(A[N_STAGES], &k); // Σ b_j k_j
            let y1 = y + incr * h;
            k[N_STAGES] = sys.rhs(&y1);
            self.core.stats.rhs_evals += N_STAGES as u64;

            // Error estimate of dop853.f: err5² / sqrt(err5² + 0.01 err3²) in the RMS norm.
            let e5 = combine(&E5, &k) * h;
            let e3 = (incr - k[0] * BHH1 - k[8] * BHH2 - k[11] * BHH3) * h;
            // With the sums of squares s5, s3 of the weighted estimates, err = s5 / sqrt(6 deno),
            // deno = s5 + 0.01 s3 (dop853.f); the controller takes its square, which needs no root.
            let w = error_weights::<S>(&y, &y1, &self.core.tol);
            let s5 = sum_sq(&e5.component_mul(&w));
            let s3 = sum_sq(&e3.component_mul(&w));
            let deno = s5 + 0.01 * s3;
            let err_sq = if deno > 0.0 { s5 * s5 / (6.0 * deno) } else { 0.0 };
            if !err_sq.is_finite() || !all_finite(&k[N_STAGES]) || !sys.admits(&y1) {
                // A value not finite, or the step's end outside the domain: shrink and retry.
                self.ctrl.last_rejected = true;
                self.core.retry_shorter(sys, h, &y1)?;
                continue;
            }
            let mut ctrl = self.ctrl;
            let (accept, hnew) = ctrl.control_sq(err_sq, h, self.core.tol.h_max);
            if !accept {
                self.ctrl = ctrl;
                self.core.stats.rejected += 1;
                self.core.h = hnew;
                continue;
            }
            // The dense output is an order lower than the step: it must hold the tolerance
            // between the step's ends too. Its error at mid-step is estimated from its defect
            // there, p'(mid) − f(p(mid)), over half the step; a step whose estimate exceeds the
            // tolerance is taken again shorter (the error is O(h^8)).
            macro_rules! dense_stages {
                ($($i:literal)*) => { $( k[$i] = sys.rhs(&(y + combine(A[$i], &k) * h)); )* };
            }
            dense_stages!(13 14 15);
            let rcont = dense_coefficients(&y, &y1, h, &k);
            let (p_mid, rate_mid) = contd8_with_rate(&rcont, 0.5);
            let defect = rate_mid / h - sys.rhs(&p_mid);
            self.core.stats.rhs_evals += (N_STAGES_EXT - N_STAGES) as u64;
            let dense_sq = sum_sq(&(defect * (0.5 * h)).component_mul(&w)) * (1.0 / 6.0);
            if !(dense_sq <= 1.0) {
                self.core.stats.rejected += 1;
                self.core.h = h * if dense_sq.is_finite() { (0.9 * dense_sq.powf(-1.0 / 16.0)).max(0.2) } else { 0.25 };
                continue;
            }

            self.ctrl = ctrl;
            self.rcont = rcont;
            self.core.accept(h, clipped, t_limit, y1, k[N_STAGES], hnew);
            return Ok(());
        }
    }

    fn dense(&self, t: f64) -> State {
        self.core.at.fraction(t).map_or(self.core.at.y, |s| contd8(&self.rcont, s))
    }

    fn dense_step(&self) -> DenseStep {
        let at = &self.core.at;
        let mut r = self.rcont;
        r[1] = at.y;
        DenseStep::Contd8 { t_prev: at.t_prev, t: at.t, r }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Jacobian;

    /// A harmonic oscillator (0, 1), a nonlinear rotation with angular speed r² (2, 3),
    /// y' = −y² (4) and the logistic equation (5): all with closed-form solutions, and nonlinear
    /// enough that the non-linear order conditions matter.
    struct Test;
    const OMEGA: f64 = 1.3;
    const Y0: [f64; 6] = [1.0, 0.0, 0.8, 0.6, 1.0, 0.1];

    impl OdeSystem for Test {
        fn rhs(&self, y: &State) -> State {
            let rho = y[2] * y[2] + y[3] * y[3];
            State::from([y[1], -OMEGA * OMEGA * y[0], -rho * y[3], rho * y[2], -y[4] * y[4], y[5] * (1.0 - y[5])])
        }
        fn jacobian(&self, y: &State) -> Jacobian {
            let rho = y[2] * y[2] + y[3] * y[3];
            let mut j = Jacobian::zeros();
            j[(0, 1)] = 1.0;
            j[(1, 0)] = -OMEGA * OMEGA;
            j[(2, 2)] = -2.0 * y[2] * y[3];
            j[(2, 3)] = -rho - 2.0 * y[3] * y[3];
            j[(3, 2)] = rho + 2.0 * y[2] * y[2];
            j[(3, 3)] = 2.0 * y[2] * y[3];
            j[(4, 4)] = -2.0 * y[4];
            j[(5, 5)] = 1.0 - 2.0 * y[5];
            j
        }
    }

    fn y0() -> State {
        State::from(Y0)
    }

    fn exact(t: f64) -> State {
        let (s, c) = (OMEGA * t).sin_cos();
        let rho = Y0[2] * Y0[2] + Y0[3] * Y0[3];
        let (sr, cr) = (rho * t).sin_cos();
        State::from([
            Y0[0] * c + Y0[1] / OMEGA * s,
            -Y0[0] * OMEGA * s + Y0[1] * c,
            Y0[2] * cr - Y0[3] * sr,
            Y0[2] * sr + Y0[3] * cr,
            Y0[4] / (1.0 + Y0[4] * t),
            1.0 / (1.0 + (1.0 / Y0[5] - 1.0) * (-t).exp()),
        ])
    }

    /// Error relative to each component's magnitude, floored at its amplitude scale (0.1): the
    /// oscillators cross zero.
    fn rel_err(a: &State, b: &State) -> f64 {
        (0..6).map(|i| (a[i] - b[i]).abs() / b[i].abs().max(0.1)).fold(0.0, f64::max)
    }

    fn adaptive(rtol: f64, atol: f64) -> Dop853 {
        let mut s = Dop853::new(Tolerances { rtol, atol, ..Tolerances::default() });
        s.reset(&Test, 0.0, y0());
        s
    }

    /// Fixed steps of size `h` to `t_end`: tolerances so loose that every step is accepted and
    /// h_max = h so the controller never proposes anything else. Returns the final error and the
    /// largest error of the dense output at mid-step.
    fn fixed(h: f64, t_end: f64) -> (f64, f64, u64) {
        let mut s = Dop853::new(Tolerances { rtol: 1e10, atol: 1e10, h_fixed: h, h_max: h });
        s.restart(&Test, 0.0, y0(), h);
        let mut dense_err: f64 = 0.0;
        while s.t() < t_end {
            s.step(&Test, t_end).unwrap();
            s.prepare_dense(&Test);
            let tm = 0.5 * (s.t_prev() + s.t());
            dense_err = dense_err.max((s.dense(tm) - exact(tm)).amax());
        }
        assert_eq!(s.stats().rejected, 0);
        ((s.y() - exact(t_end)).amax(), dense_err, s.stats().steps)
    }

    #[test]
    fn coefficients_satisfy_basic_order_conditions() {
        // Row sums of the matrix equal the nodes.
        for i in 1..N_STAGES_EXT {
            let sum: f64 = A[i].iter().map(|&(_, a)| a).sum();
            let c = if i == N_STAGES { 1.0 } else { C[i] };
            assert!((sum - c).abs() < 1e-14, "row {i}: {sum} vs {c}");
        }
        let pow = |j: usize, q: i32| C[j].powi(q);
        // Bushy trees up to order 8 for b; Σ b_i a_ij c_j^q = 1/((q+1)(q+2)) up to order 8.
        for q in 0..8 {
            let s: f64 = A[N_STAGES].iter().map(|&(j, b)| b * pow(j, q)).sum();
            assert!((s - 1.0 / (q as f64 + 1.0)).abs() < 1e-14, "q = {q}: {s}");
        }
        for q in 0..6 {
            let s: f64 =
                A[N_STAGES].iter().map(|&(i, b)| b * A[i].iter().map(|&(j, a)| a * pow(j, q)).sum::<f64>()).sum();
            let expect = 1.0 / ((q as f64 + 1.0) * (q as f64 + 2.0));
            assert!((s - expect).abs() < 1e-13, "q = {q}: {s} vs {expect}");
        }
        // The 5th- and 3rd-order estimates vanish on polynomials up to their order.
        for q in 0..5 {
            let s: f64 = E5.iter().map(|&(j, e)| e * pow(j, q)).sum();
            assert!(s.abs() < 1e-13, "E5, q = {q}: {s}");
        }
        for q in 0..3 {
            let b: f64 = A[N_STAGES].iter().map(|&(j, b)| b * pow(j, q)).sum();
            let s = b - BHH1 * pow(0, q) - BHH2 * pow(8, q) - BHH3 * pow(11, q);
            assert!(s.abs() < 1e-14, "E3, q = {q}: {s}");
        }
    }

    /// The weights b_j(s) of the dense output at the fraction s (k_j as formal symbols).
    fn dense_weights(s: f64) -> [f64; N_STAGES_EXT] {
        let mut w = [0.0; N_STAGES_EXT];
        for j in 0..N_STAGES_EXT {
            let mut k = [State::zeros(); N_STAGES_EXT];
            k[j][0] = 1.0;
            let y1 = combine(A[N_STAGES], &k);
            w[j] = contd8(&dense_coefficients(&State::zeros(), &y1, 1.0, &k), s)[0];
        }
        w
    }

    #[test]
    fn dense_output_weights_satisfy_order_conditions() {
        let c = |j: usize| if j == N_STAGES { 1.0 } else { C[j] };
        for s in [0.0, 0.3, 0.5, 0.77, 1.0] {
            let w = dense_weights(s);
            for q in 0..7 {
                let sum: f64 = (0..N_STAGES_EXT).map(|j| w[j] * c(j).powi(q)).sum();
                let expect = s.powi(q + 1) / (q as f64 + 1.0);
                assert!((sum - expect).abs() < 1e-13, "s = {s}, q = {q}: {sum} vs {expect}");
            }
            for q in 0..5 {
                let sum: f64 =
                    (0..N_STAGES_EXT).map(|i| w[i] * A[i].iter().map(|&(j, a)| a * c(j).powi(q)).sum::<f64>()).sum();
                let expect = s.powi(q + 2) / ((q as f64 + 1.0) * (q as f64 + 2.0));
                assert!((sum - expect).abs() < 1e-13, "s = {s}, q = {q}: {sum} vs {expect}");
            }
        }
        // The ends: the step's start and its 8th-order solution.
        let (w0, w1) = (dense_weights(0.0), dense_weights(1.0));
        for j in 0..N_STAGES_EXT {
            let b = A[N_STAGES].iter().find(|&&(i, _)| i == j).map_or(0.0, |&(_, b)| b);
            assert!(w0[j].abs() < 1e-15 && (w1[j] - b).abs() < 1e-15, "{j}");
        }
    }

    #[test]
    fn tight_tolerance_matches_the_exact_solution() {
        let t_end = 10.0;
        let mut s = adaptive(1e-12, 1e-14);
        while s.t() < t_end {
            s.step(&Test, t_end).unwrap();
        }
        assert_eq!(s.t(), t_end);
        let e = rel_err(s.y(), &exact(t_end));
        eprintln!("rtol 1e-12: rel err {e:e}, {:?}", s.stats());
        assert!(e < 1e-11, "{e:e}");
        // Accuracy must be bought with steps: a looser tolerance takes fewer and is less exact.
        let mut l = adaptive(1e-6, 1e-8);
        while l.t() < t_end {
            l.step(&Test, t_end).unwrap();
        }
        let el = rel_err(l.y(), &exact(t_end));
        eprintln!("rtol 1e-6: rel err {el:e}, {:?}", l.stats());
        assert!(el < 1e-5 && el > e, "{el:e}");
        assert!(l.stats().steps < s.stats().steps);
    }

    #[test]
    fn fixed_steps_converge_with_order_eight() {
        // h = 0.1 would already be at the round-off floor (global error ~1e-13).
        let t_end = 8.0;
        let (e1, d1, n1) = fixed(0.8, t_end);
        let (e2, d2, n2) = fixed(0.4, t_end);
        let (e3, d3, _) = fixed(0.2, t_end);
        assert_eq!((n1, n2), (10, 20));
        let p12 = (e1 / e2).log2();
        let p23 = (e2 / e3).log2();
        let q23 = (d2 / d3).log2();
        eprintln!("errors {e1:e} {e2:e} {e3:e}, orders {p12:.3} {p23:.3}");
        eprintln!("dense errors {d1:e} {d2:e} {d3:e}, orders {:.3} {q23:.3}", (d1 / d2).log2());
        assert!(p12 > 7.3 && p23 > 7.3, "{p12} {p23}");
        assert!(p12 < 9.5 && p23 < 9.5, "{p12} {p23}");
        // The dense output is of order 7 (local error O(h^8)), far above a cubic Hermite's.
        assert!(q23 > 6.5, "{d2:e} {d3:e}");
    }

    #[test]
    fn dense_output_is_accurate_inside_steps() {
        let t_end = 10.0;
        let mut s = adaptive(1e-10, 1e-12);
        let mut worst: f64 = 0.0;
        let mut worst_end: f64 = 0.0;
        while s.t() < t_end {
            s.step(&Test, t_end).unwrap();
            let (a, b) = (s.t_prev(), s.t());
            assert!(b > a);
            // The dense output is there after every step, without further evaluations.
            let rhs_before = s.stats().rhs_evals;
            s.prepare_dense(&Test);
            assert_eq!(s.stats().rhs_evals, rhs_before);
            for frac in [0.25, 0.5, 0.75] {
                let tm = a + frac * (b - a);
                worst = worst.max(rel_err(&s.dense(tm), &exact(tm)));
            }
            assert!((s.dense(b) - s.y()).amax() < 1e-14);
            assert!((s.dense(a) - exact(a)).amax() < 1e-9);
            worst_end = worst_end.max(rel_err(s.y(), &exact(b)));
        }
        eprintln!("rtol 1e-10: worst rel err at step ends {worst_end:e}");
        eprintln!("rtol 1e-10: worst dense rel err {worst:e} over {} steps", s.stats().steps);
        assert!(worst <= 1e-9, "{worst:e}");
    }

    #[test]
    fn lands_exactly_on_t_limit() {
        let mut s = adaptive(1e-8, 1e-10);
        let mut t_old = 0.0;
        for t_limit in [0.3, 1.7, 1.7 + 1e-9, 2.0, 1e1 / 3.0, 7.0] {
            while s.t() < t_limit {
                s.step(&Test, t_limit).unwrap();
                assert!(s.t() <= t_limit && s.t() > t_old);
                assert_eq!(s.t_prev(), t_old);
                t_old = s.t();
            }
            assert_eq!(s.t(), t_limit);
            assert!(rel_err(s.y(), &exact(t_limit)) < 1e-6);
        }
        // One huge proposed step is clipped onto the limit in one go.
        let mut s = Dop853::new(Tolerances { rtol: 1e10, atol: 1e10, ..Tolerances::default() });
        s.restart(&Test, 0.0, y0(), 5.0);
        s.step(&Test, 0.123).unwrap();
        assert_eq!((s.t_prev(), s.t(), s.stats().steps), (0.0, 0.123, 1));
        assert!(s.h_next() >= 5.0);
    }

    /// y' = −y (first component), with the right-hand side NaN for y < 0, and a second
    /// system y' = −1 that runs into that wall at t = 1.
    struct Wall {
        slope: f64,
    }
    impl OdeSystem for Wall {
        fn rhs(&self, y: &State) -> State {
            let v = if y[0] >= 0.0 { if self.slope == 0.0 { -y[0] } else { -self.slope } } else { f64::NAN };
            State::from([v, 0.0, 0.0, 0.0, 0.0, 0.0])
        }
        fn jacobian(&self, _: &State) -> Jacobian {
            Jacobian::zeros()
        }
    }

    #[test]
    fn non_finite_stages_shrink_the_step_and_a_wall_is_an_error() {
        let sys = Wall { slope: 0.0 };
        let mut s = Dop853::new(Tolerances::default());
        s.restart(&sys, 0.0, State::from([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), 10.0); // stages of this step go far below zero
        while s.t() < 3.0 {
            s.step(&sys, 3.0).unwrap();
            assert!(s.y()[0].is_finite() && s.rcont.iter().all(all_finite));
        }
        assert!(s.stats().rejected > 0);
        assert!((s.y()[0] - (-3f64).exp()).abs() < 1e-9, "{}", s.y()[0]);
        // Beyond the wall at t = 1 there is no way on.
        let sys = Wall { slope: 1.0 };
        let mut s = Dop853::new(Tolerances::default());
        s.reset(&sys, 0.0, State::from([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
        let err = loop {
            match s.step(&sys, 3.0) {
                Ok(()) => assert!(s.t() <= 1.0 + 1e-12 && s.y()[0] >= 0.0, "{} {}", s.t(), s.y()[0]),
                Err(e) => break e,
            }
        };
        eprintln!("{err}, {:?}", s.stats());
        assert!(matches!(err, SolverError::NonFinite { .. } | SolverError::StepSizeTooSmall { .. }), "{err:?}");
        assert!((s.t() - 1.0).abs() < 1e-6, "{}", s.t());
    }

    #[test]
    fn step_size_too_small_is_reported() {
        // y' = y² blows up at t = 1; an ever tighter step must eventually fail rather than loop.
        struct Blow;
        impl OdeSystem for Blow {
            fn rhs(&self, y: &State) -> State {
                y.map(|v| v * v)
            }
            fn jacobian(&self, y: &State) -> Jacobian {
                Jacobian::from_diagonal(&(y * 2.0))
            }
        }
        let mut s = Dop853::new(Tolerances { rtol: 1e-10, atol: 1e-10, ..Tolerances::default() });
        s.reset(&Blow, 0.0, State::repeat(1.0));
        let mut n = 0;
        let r = loop {
            n += 1;
            assert!(n < 100_000);
            if let Err(e) = s.step(&Blow, 2.0) {
                break e;
            }
        };
        assert!((s.t() - 1.0).abs() < 1e-6, "{}", s.t());
        assert!(matches!(r, SolverError::StepSizeTooSmall { .. } | SolverError::NonFinite { .. }), "{r:?}");
    }
}
