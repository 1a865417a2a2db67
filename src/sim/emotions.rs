//! The emotion model of sections 3.1–3.2: pointing emotions (fear, hope)
//! from the learning of the pointed state–action pair, feedback emotions
//! (sadness, joy) from the participant's feedback (Transparent Interactive
//! Reinforcement Learning using Emotional Behaviours; the transparency model
//! expresses them, and any emotion-driven learner may).
//!
//! **Pointing emotions** (eqs 1–3, table 1). For the pair (s, a) being
//! pointed, with Q and Q′ its value before and after its latest update and
//! TD, TD′ the TD errors of its two latest updates:
//!
//! - valence positive iff D_q = |(Q′ − Q) / Q| ≤ 0.1 (eq. 2);
//! - ΔTD = |(TD′ − TD) / |TD|| (eq. 3);
//! - table 1: ΔTD < 0.25 → hope_high / fear_low; 0.25 ≤ ΔTD < 0.5 → hope /
//!   fear; ΔTD ≥ 0.5 → hope_low / fear_high (positive / negative valence).
//!
//! **Feedback emotions** (eqs 4–5, table 2). For a feedback R′ after the
//! previous feedback R: negative R′ → sadness, zero → indifference (no
//! emotion), positive → joy; ΔR = |(R′ − R) / |R||; table 2: ΔR < 0.25 →
//! joy_low / sadness_low; 0.25 ≤ ΔR < 0.5 → joy / sadness; ΔR ≥ 0.5 →
//! joy_high / sadness_high.
//!
//! **The undefined cases**, fixed here (the paper initialises TD and ΔTD at
//! −∞ and says nothing about zero denominators):
//!
//! 1. A relative change `|new − old| / |old|` ([`relative_change`]) is 0
//!    when `new = old` (including 0/0: nothing changed), +∞ when `old = 0`
//!    and `new ≠ 0` (any change from nothing is maximal), and 1 when `old` is
//!    infinite and `new` finite: lim_{|x|→∞} |y − x| / |x| = 1.
//! 2. A pair never updated still has TD = −∞: nothing is known about it. The
//!    paper says knowledge is maximal (hope_high) when TD converges to 0;
//!    TD = −∞ is the opposite end, so such a pair is pointed with
//!    **fear_high**.
//! 3. At the first update of a pair TD goes from −∞ to a finite TD′, so by
//!    rule 1 ΔTD = 1 (the high-intensity row of table 1 for the paper's
//!    thresholds).
//! 4. Before the first feedback of a session the previous feedback is 0
//!    ("nothing received"), so by rule 1 a first non-zero feedback has
//!    ΔR = +∞: joy_high or sadness_high.
//!
//! A NaN change (it cannot arise from finite inputs) falls in the high row.

/// The four emotion families (section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Family {
    /// Negative uncertainty about an action (pointing).
    Fear,
    /// Positive certainty about an action (pointing).
    Hope,
    /// Response to negative feedback.
    Sadness,
    /// Response to positive feedback.
    Joy,
}

/// The intensity of an emotion (the subscripts of eqs 1 and 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Intensity {
    /// `_low`.
    Low,
    /// No subscript.
    Mid,
    /// `_high`.
    High,
}

impl Intensity {
    /// 0, 1, 2 for low, middle, high.
    pub fn index(self) -> usize {
        match self {
            Intensity::Low => 0,
            Intensity::Mid => 1,
            Intensity::High => 2,
        }
    }
}

/// One of the twelve emotions of eqs 1 and 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Emotion {
    /// Fear, hope, sadness or joy.
    pub family: Family,
    /// Low, middle or high.
    pub intensity: Intensity,
}

impl Emotion {
    /// The emotion of `family` at `intensity`.
    pub const fn new(family: Family, intensity: Intensity) -> Self {
        Emotion { family, intensity }
    }

    /// Whether this is a pointing emotion (fear or hope).
    pub fn is_pointing(&self) -> bool {
        matches!(self.family, Family::Fear | Family::Hope)
    }

    /// The paper's name in snake_case: `fear_low`, `fear`, `fear_high`,
    /// `hope_low`, …, `joy_high` (table 3).
    pub fn name(&self) -> &'static str {
        use Family::*;
        use Intensity::*;
        match (self.family, self.intensity) {
            (Fear, Low) => "fear_low",
            (Fear, Mid) => "fear",
            (Fear, High) => "fear_high",
            (Hope, Low) => "hope_low",
            (Hope, Mid) => "hope",
            (Hope, High) => "hope_high",
            (Sadness, Low) => "sadness_low",
            (Sadness, Mid) => "sadness",
            (Sadness, High) => "sadness_high",
            (Joy, Low) => "joy_low",
            (Joy, Mid) => "joy",
            (Joy, High) => "joy_high",
        }
    }
}

/// The emotion thresholds of tables 1 and 2 and eq. 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Eq. 2: the valence is positive when D_q ≤ this.
    pub valence: f64,
    /// Table 1 row boundaries for ΔTD.
    pub pointing: [f64; 2],
    /// Table 2 row boundaries for ΔR.
    pub feedback: [f64; 2],
}

impl Thresholds {
    /// The paper's values: 0.1, (0.25, 0.5), (0.25, 0.5).
    pub fn paper() -> Self {
        Thresholds { valence: 0.1, pointing: [0.25, 0.5], feedback: [0.25, 0.5] }
    }
}

/// `|new − old| / |old|` with the conventions of the module docs (rule 1):
/// 0 when `new = old`, 1 when `old` is infinite and `new` finite, +∞ when
/// `old = 0 ≠ new`.
pub fn relative_change(new: f64, old: f64) -> f64 {
    if new == old {
        0.0
    } else if old.is_infinite() && new.is_finite() {
        1.0
    } else if old == 0.0 {
        f64::INFINITY
    } else {
        ((new - old) / old).abs()
    }
}

/// The row of table 1 or 2 for a change `delta`: `< t[0]` low row, `< t[1]`
/// middle row, otherwise (and for NaN) the high row.
fn row(delta: f64, t: [f64; 2]) -> usize {
    if delta < t[0] {
        0
    } else if delta < t[1] {
        1
    } else {
        2
    }
}

/// Table 1: the pointing emotion for valence `positive` and `delta_td` = ΔTD.
/// Positive valence: hope_high, hope, hope_low down the rows; negative:
/// fear_low, fear, fear_high.
pub fn pointing_emotion(positive: bool, delta_td: f64, t: &Thresholds) -> Emotion {
    use Intensity::*;
    let r = row(delta_td, t.pointing);
    if positive {
        Emotion::new(Family::Hope, [High, Mid, Low][r])
    } else {
        Emotion::new(Family::Fear, [Low, Mid, High][r])
    }
}

/// Table 2: the feedback emotion for feedback `r` after `previous` (0 before
/// the first feedback): `None` (indifference) for r = 0, otherwise joy or
/// sadness with the intensity of ΔR = [`relative_change`]`(r, previous)`.
pub fn feedback_emotion(r: f64, previous: f64, t: &Thresholds) -> Option<Emotion> {
    use Intensity::*;
    if r == 0.0 || r.is_nan() {
        return None;
    }
    let intensity = [Low, Mid, High][row(relative_change(r, previous), t.feedback)];
    Some(Emotion::new(if r > 0.0 { Family::Joy } else { Family::Sadness }, intensity))
}

/// What the robot remembers about the learning of one state–action pair:
/// its value before and after the latest update and the TD errors of the two
/// latest updates (−∞ before there was one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairHistory {
    /// Q(s, a) before the latest update.
    pub q_before: f64,
    /// Q(s, a) after the latest update (the current value).
    pub q_after: f64,
    /// TD error of the update before the latest one (−∞ if none).
    pub td_before: f64,
    /// TD error of the latest update (−∞ if none).
    pub td: f64,
    /// Number of updates so far.
    pub updates: u32,
}

impl PairHistory {
    /// A pair with value `q` that was never updated.
    pub fn new(q: f64) -> Self {
        PairHistory { q_before: q, q_after: q, td_before: f64::NEG_INFINITY, td: f64::NEG_INFINITY, updates: 0 }
    }

    /// Records an update from `before` to `after` with TD error `td`.
    pub fn record(&mut self, before: f64, after: f64, td: f64) {
        self.q_before = before;
        self.q_after = after;
        self.td_before = self.td;
        self.td = td;
        self.updates = self.updates.saturating_add(1);
    }

    /// D_q of eq. 2 for the latest update.
    pub fn d_q(&self) -> f64 {
        relative_change(self.q_after, self.q_before)
    }

    /// ΔTD of eq. 3 for the latest update (1 after the first, rule 3).
    pub fn delta_td(&self) -> f64 {
        relative_change(self.td, self.td_before)
    }

    /// The emotion elicited when the pair is pointed: fear_high before any
    /// update (rule 2), otherwise table 1 with the valence of eq. 2.
    pub fn pointing_emotion(&self, t: &Thresholds) -> Emotion {
        if self.updates == 0 {
            return Emotion::new(Family::Fear, Intensity::High);
        }
        pointing_emotion(self.d_q() <= t.valence, self.delta_td(), t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_change_conventions() {
        assert_eq!(relative_change(1.5, 1.0), 0.5);
        assert_eq!(relative_change(-1.5, -1.0), 0.5);
        assert_eq!(relative_change(0.0, 0.0), 0.0);
        assert_eq!(relative_change(2.0, 0.0), f64::INFINITY);
        assert_eq!(relative_change(-0.3, f64::NEG_INFINITY), 1.0);
        assert_eq!(relative_change(f64::NEG_INFINITY, f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn history_tracks_the_two_latest_updates() {
        let t = Thresholds::paper();
        let mut h = PairHistory::new(0.004);
        assert_eq!(h.pointing_emotion(&t).name(), "fear_high");
        h.record(0.004, 0.5, 0.996);
        assert_eq!(h.delta_td(), 1.0);
        assert_eq!(h.pointing_emotion(&t).name(), "fear_high");
        // Q 1.0 → 1.05 (D_q = 0.05), TD 0.9 → 1.0 (ΔTD = 1/9): hope_high.
        h.record(1.0, 1.05, 0.9);
        h.record(1.0, 1.05, 1.0);
        assert!((h.delta_td() - 1.0 / 9.0).abs() < 1e-12);
        assert_eq!(h.pointing_emotion(&t).name(), "hope_high");
        assert_eq!(h.updates, 3);
    }
}
