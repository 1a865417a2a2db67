//! Questionnaire responders: a latent position on a rating scale becomes an
//! integer answer through the participant's response style and item noise.
//!
//! answer = clamp(round(m + e·(x − m) + a·𝟙(agreement item) + ε), min, max),
//! ε ~ N(0, σ²), where m is the scale midpoint, x the latent position of the
//! answer (in scale points), e the participant's extremity (e > 1 pushes
//! answers to the ends, e < 1 to the middle), a the acquiescence (a shift
//! towards "agree" that applies to agreement items only, whatever their
//! keying) and σ the item noise. This is the additive response-style model of
//! Baumgartner & Steenkamp, "Response styles in marketing research", J.
//! Marketing Research 38 (2001), with extremity as a scale stretch.

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::random::normal;

/// The response-style parameters of a population (`[MODEL.population.response_style]`
/// of a study file): what [`ResponseStyle`]s are drawn from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ResponseStyleConfig {
    /// sd of the acquiescence shift (scale points, agreement items).
    pub acquiescence_sd: f64,
    /// Mean extremity (stretch of the latent around the midpoint; 1 = none).
    pub extremity_mean: f64,
    /// sd of extremity between participants.
    pub extremity_sd: f64,
    /// sd of item-level noise (scale points).
    pub item_noise: f64,
}

/// An integer rating scale `min..=max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Scale {
    /// Lowest answer.
    pub min: i64,
    /// Highest answer.
    pub max: i64,
}

impl Scale {
    /// `(min + max) / 2`.
    pub fn midpoint(&self) -> f64 {
        (self.min + self.max) as f64 / 2.0
    }

    /// The reverse-scored value `min + max − v`.
    pub fn reverse(&self, v: i64) -> i64 {
        self.min + self.max - v
    }

    /// `v` if the item is positively keyed, its reverse otherwise.
    pub fn score(&self, v: i64, reverse: bool) -> i64 {
        if reverse {
            self.reverse(v)
        } else {
            v
        }
    }
}

/// A participant's response style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseStyle {
    /// Shift of agreement answers (scale points).
    pub acquiescence: f64,
    /// Stretch around the midpoint (1 = none).
    pub extremity: f64,
}

impl ResponseStyle {
    /// Draws a style: acquiescence ~ N(0, `acquiescence_sd`²), extremity ~
    /// N(`extremity_mean`, `extremity_sd`²) bounded below at 0.1.
    pub fn draw<R: Rng + ?Sized>(rng: &mut R, acquiescence_sd: f64, extremity_mean: f64, extremity_sd: f64) -> Self {
        let acquiescence = normal(rng, 0.0, acquiescence_sd);
        let extremity = normal(rng, extremity_mean, extremity_sd).max(0.1);
        ResponseStyle { acquiescence, extremity }
    }
}

/// The answer to one item whose latent position is `latent` (one normal draw).
/// For a reverse-keyed item pass the latent of *agreeing with the statement*
/// (see [`keyed_latent`]).
pub fn respond<R: Rng + ?Sized>(
    rng: &mut R,
    scale: Scale,
    latent: f64,
    style: &ResponseStyle,
    agreement: bool,
    noise_sd: f64,
) -> i64 {
    let m = scale.midpoint();
    let shift = if agreement { style.acquiescence } else { 0.0 };
    let x = m + style.extremity * (latent - m) + shift + normal(rng, 0.0, noise_sd);
    let x = if x.is_finite() { x.round() } else { m.round() };
    (x as i64).clamp(scale.min, scale.max)
}

/// The latent agreement with an item given the latent level `trait_latent`
/// of what the questionnaire measures: the level itself for positively keyed
/// items, its mirror `2m − x` for reverse-keyed ones.
pub fn keyed_latent(scale: Scale, trait_latent: f64, reverse: bool) -> f64 {
    if reverse {
        2.0 * scale.midpoint() - trait_latent
    } else {
        trait_latent
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::engine::stream_rng;

    #[test]
    fn answers_stay_on_the_scale_and_follow_the_latent() {
        let s = Scale { min: 1, max: 7 };
        let style = ResponseStyle { acquiescence: 0.0, extremity: 1.0 };
        let mut rng = stream_rng(1, 0, 0);
        for latent in [-10.0, 0.0, 4.0, 20.0, f64::NAN] {
            let v = respond(&mut rng, s, latent, &style, true, 1.0);
            assert!((1..=7).contains(&v));
        }
        assert_eq!(respond(&mut rng, s, 5.2, &style, true, 0.0), 5);
        assert_eq!(s.reverse(2), 6);
        assert_eq!(keyed_latent(s, 6.0, true), 2.0);
        let yes = ResponseStyle { acquiescence: 1.0, extremity: 1.0 };
        assert_eq!(respond(&mut rng, s, 4.0, &yes, true, 0.0), 5);
        assert_eq!(respond(&mut rng, s, 4.0, &yes, false, 0.0), 4);
    }
}
