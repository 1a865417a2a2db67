//! The `[transparency]` table: everything specific to study 2, a robot that
//! learns a Mastermind code from a participant's feedback and expresses
//! emotions about its learning (*Transparent Interactive Reinforcement
//! Learning using Emotional Behaviours*; "the
//! paper" below).
//!
//! Every number the paper fixes is a value in `studies/transparency.toml`
//! (the emotion thresholds of tables 1 and 2, the feedback range, the
//! demographics of section 5); what it leaves open (α, γ, exploration, the
//! virtual participant) is declared there too, with the reasoning in the
//! file's comments. The field docs below give the paper section of a field.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::config::{Checker, ConfigError, Design, ModelTable, StudyFile};
use crate::sim::likert::ResponseStyleConfig;

/// Numeric columns of the transparency participants table: what
/// `[analysis] metrics` may name.
pub const PARTICIPANT_METRICS: [&str; 10] = [
    "empathic_concern",
    "believed_learned",
    "understood_next_move",
    "meets_expectations",
    "mean_reward",
    "switched_strategy",
    "attempts_to_solve",
    "age",
    "robot_experience",
    "fear_of_machines",
];

/// The largest permuted block `[transparency.allocation] block_size` may ask for.
pub const MAX_BLOCK_SIZE: usize = 10_000;

/// The most attempts `[transparency.robot] max_attempts` may allow.
pub const MAX_ATTEMPTS: usize = 100_000;

/// The IRI Empathic Concern subscale (section 4.2).
pub const EC_QUESTIONNAIRE: &str = "empathic_concern";
/// Item ids of [`EC_QUESTIONNAIRE`], in presentation order; they are also the
/// scored item columns of the participants table.
pub const EC_ITEMS: [&str; 7] = ["ec1", "ec2", "ec3", "ec4", "ec5", "ec6", "ec7"];
/// "Do you think the robot learned from your feedback?" (section 4.2).
pub const LEARNED_QUESTIONNAIRE: &str = "learned";
/// The item of [`LEARNED_QUESTIONNAIRE`]: no / unsure / yes on a 3-point scale.
pub const LEARNED_ITEM: &str = "believed_learned";
/// "What was your expectation of the robot after your feedback?".
pub const EXPECTATION_QUESTIONNAIRE: &str = "expectation";
/// The item of [`EXPECTATION_QUESTIONNAIRE`]: did not / did understand its next move (2 points).
pub const EXPECTATION_ITEM: &str = "understood_next_move";
/// "How well does the robot meet your expectations?" (5-point).
pub const MEETS_QUESTIONNAIRE: &str = "meets_expectations";
/// The item of [`MEETS_QUESTIONNAIRE`].
pub const MEETS_ITEM: &str = "meets_expectations";
/// The perception of robots asked before the interaction.
pub const ATTITUDE_QUESTIONNAIRE: &str = "attitude";
/// "To what extent do you fear that machines will become out of control?" (5-point).
pub const FEAR_ITEM: &str = "fear_of_machines";

/// `[transparency]`: allocation, robot, conditions, participants, answers, outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TransparencyModel {
    /// How participants are assigned to the conditions (section 4.1).
    pub allocation: AllocationConfig,
    /// The Mastermind decoder and its emotion model (sections 3.1–3.4).
    pub robot: RobotConfig,
    /// What the robot expresses in each condition (section 3.3), one entry per level.
    pub conditions: BTreeMap<String, ConditionConfig>,
    /// The virtual participants' traits.
    pub population: Population,
    /// How the post-questionnaire answers arise from what a participant saw.
    pub answers: Answers,
    /// Which tables the simulation produces besides the participants table.
    #[serde(default)]
    pub output: OutputConfig,
}

/// `[transparency.allocation]`: permuted-block randomisation. Participants
/// `b·k … b·k + k − 1` form block b; every block holds each condition
/// `k / levels` times in a random order (Schulz & Grimes, "Generation of
/// allocation sequences in randomised trials", Lancet 359, 2002).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AllocationConfig {
    /// Block size k, a multiple of the number of levels.
    pub block_size: usize,
}

/// `[transparency.robot]` (sections 3.1–3.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Learning rate α of eqs 6–7 (not in the paper).
    pub alpha: f64,
    /// Discount γ of eq. 6 (not in the paper).
    pub gamma: f64,
    /// Exploration: each pointing is a uniformly random ball with probability ε,
    /// otherwise the greedy one (not in the paper).
    pub epsilon: f64,
    /// Q(s, a) ~ `q_init_scale` · U(0, 1) at the start (breaks ties at random).
    pub q_init_scale: f64,
    /// The most attempts a session lasts when the code is not found.
    pub max_attempts: usize,
    /// Lowest and highest feedback, `[-3, 3]` (section 3.3).
    pub reward_range: [i64; 2],
    /// Eq. 2: the pointing emotion has positive valence when
    /// |(Q′ − Q) / Q| ≤ this (0.1).
    pub valence_threshold: f64,
    /// Table 1: ΔTD thresholds between low / middle / high rows (0.25, 0.5).
    pub pointing_thresholds: [f64; 2],
    /// Table 2: ΔR thresholds between low / middle / high rows (0.25, 0.5).
    pub feedback_thresholds: [f64; 2],
}

/// `[transparency.conditions.NAME]`: which emotion categories the robot
/// expresses (section 3.3: C1 feedback emotions, C2 both).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConditionConfig {
    /// Fear / hope while pointing (section 3.1).
    pub pointing_emotions: bool,
    /// Sadness / joy after the feedback (section 3.2).
    pub feedback_emotions: bool,
}

/// `[transparency.population]`: trait distributions of the virtual participants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Population {
    /// P(the secret code is two balls of one colour); otherwise two different
    /// colours, every pair equally likely (section 4.1: free choice).
    pub code_repeat_share: f64,
    /// Latent empathic concern on the EC item scale: N(mean, sd²).
    pub empathic_concern: LatentTrait,
    /// How feedback values are chosen.
    pub rewarding: Rewarding,
    /// How the robot's expressed emotions raise the feedback.
    pub empathy: Empathy,
    /// Strategy switching (section 5.2).
    pub switching: Switching,
    /// Demographics (section 5).
    pub demographics: Demographics,
    /// Questionnaire response styles (shared with the other models).
    pub response_style: ResponseStyleConfig,
}

/// A normally distributed latent trait.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LatentTrait {
    /// Population mean.
    pub mean: f64,
    /// Between-participant sd.
    pub sd: f64,
}

/// `[transparency.population.rewarding]`: the feedback for a guess with c
/// right balls has latent `grade[c] + bias + empathic bonus + ε`,
/// ε ~ N(0, `noise`²), rounded and clamped to the feedback range; an extreme
/// value (±3) is pulled one step inwards with the participant's avoidance
/// probability.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Rewarding {
    /// Grade of a guess with 0, 1 and 2 right balls.
    pub grade: [f64; 3],
    /// Mean of the participant's positivity bias (section 5.2: "a positive bias").
    pub positivity_mean: f64,
    /// Between-participant sd of the positivity bias.
    pub positivity_sd: f64,
    /// sd of the attempt-to-attempt noise of the latent feedback.
    pub noise: f64,
    /// Mean of the Beta distribution of P(avoid an extreme value).
    pub avoidance_mean: f64,
    /// Concentration (a + b) of that Beta distribution.
    pub avoidance_concentration: f64,
}

/// `[transparency.population.empathy]`: the empathic bonus of a feedback is
/// `gain · (EC − min) / (max − min) · d`, where EC is the latent empathic
/// concern on the EC scale and d the display the participant has just seen:
/// the sum, over the emotions expressed since the previous feedback (that
/// feedback's emotion and the attempt's pointing emotions), of the family
/// weight times the intensity weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Empathy {
    /// Feedback points per unit of display at the highest empathic concern.
    pub gain: f64,
    /// Weight of a fear display.
    pub fear: f64,
    /// Weight of a hope display.
    pub hope: f64,
    /// Weight of a sadness display.
    pub sadness: f64,
    /// Weight of a joy display.
    pub joy: f64,
    /// Weights of the low, middle and high intensity of an emotion.
    pub intensity: [f64; 3],
}

/// `[transparency.population.switching]`: after a positive feedback for a
/// wrong guess the participant watches what the robot does with it; the
/// evidence e that the reward misled it is `(r / max reward) · (repeat ·
/// [same guess again] + hope · number of hope displays while pointing a ball
/// that is not in the code)`, and they switch to smaller feedback with
/// probability `1 − exp(−λ e)`, λ their propensity ~ LogNormal. After the
/// switch the empathic bonus is gone and only `retained_bias` of the
/// positivity bias is left. The condition enters only through what the robot
/// shows: C1 shows no pointing emotions, so only the repeat is evidence there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Switching {
    /// Median propensity λ.
    pub propensity_median: f64,
    /// sd of ln λ.
    pub propensity_log_sd: f64,
    /// Evidence of the robot repeating the rewarded wrong guess.
    pub repeat_evidence: f64,
    /// Evidence of each hope display on a ball that is not in the code.
    pub hope_evidence: f64,
    /// Share of the positivity bias kept after switching.
    pub retained_bias: f64,
}

/// `[transparency.population.demographics]` (section 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Demographics {
    /// Mean age: age = `age_min` + a log-normal excess truncated at
    /// `age_max`, fitted to mean `age_mean` and sd `age_sd`, in whole years
    /// (a right-skewed sample such as 18–60, mean 28, sd 9).
    pub age_mean: f64,
    /// sd of age.
    pub age_sd: f64,
    /// Youngest participant.
    pub age_min: f64,
    /// Oldest participant.
    pub age_max: f64,
    /// Share of men (19 of 28).
    pub male_share: f64,
    /// Share with previous experience with robots (75 %).
    pub robot_experience_share: f64,
    /// Latent fear that machines get out of control on its 5-point scale.
    pub fear_of_machines: LatentTrait,
}

/// `[transparency.answers]`: one latent model per post-questionnaire item.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Answers {
    /// "Do you think the robot learned from your feedback?"
    pub learned: AnswerModel,
    /// "What was your expectation of the robot after your feedback?"
    pub expectation: AnswerModel,
    /// "How well does the robot meet your expectations?"
    pub meets: AnswerModel,
}

/// The latent answer (in scale points from the scale's midpoint) =
/// `bias + solved·[code found] + contingency·(2c − 1) + progress·p +
/// confidence·(h − ½) − length·(attempts − 1)/(max_attempts − 1) +
/// expressiveness·x + N(0, noise²)`, where c is the share of feedbacks the
/// robot's next guess responded to sensibly, p the rise of the share of hope
/// among the pointing emotions shown (second half − first half of the
/// session), h that share in the second half (p and h are 0 and ½ when no
/// pointing emotion was shown), and x the emotions shown per attempt. It is
/// answered through the participant's response style.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AnswerModel {
    /// Shift.
    pub bias: f64,
    /// Weight of having seen the robot find the code.
    pub solved: f64,
    /// Weight of the robot's sensible responses to the feedback.
    pub contingency: f64,
    /// Weight of the visible rise in confidence (pointing emotions).
    pub progress: f64,
    /// Weight of the confidence shown late in the session.
    pub confidence: f64,
    /// Weight of the session's length.
    pub length: f64,
    /// Weight of the emotions shown per attempt.
    pub expressiveness: f64,
    /// sd of the participant-level noise.
    pub noise: f64,
}

/// `[transparency.output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Produce the attempts table.
    #[serde(default = "yes")]
    pub attempts: bool,
    /// Produce the items table.
    #[serde(default = "yes")]
    pub items: bool,
}

fn yes() -> bool {
    true
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig { attempts: true, items: true }
    }
}

impl ModelTable for TransparencyModel {
    /// Checks ranges and references against the rest of `file`.
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
        let s = &file.study;
        if s.design != Design::Between {
            return Err(ck.err(
                "study.design",
                "the transparency study is a between-participants design (`design = \"between\"`)",
            ));
        }
        if s.episodes != 1 {
            return Err(ck.err(
                "study.episodes",
                "the transparency model runs one teaching session per participant (`episodes = 1`); its length is `transparency.robot.max_attempts`",
            ));
        }
        let levels = &s.conditions.levels;
        let k = self.allocation.block_size;
        if k > MAX_BLOCK_SIZE {
            return Err(ck.err(
                "transparency.allocation.block_size",
                format!("at most {MAX_BLOCK_SIZE} (a block is shuffled for every participant), got {k}"),
            ));
        }
        if k == 0 || !k.is_multiple_of(levels.len()) {
            return Err(ck.err(
                "transparency.allocation.block_size",
                format!("must be a positive multiple of the number of levels ({}), got {k}", levels.len()),
            ));
        }
        for level in levels {
            if !self.conditions.contains_key(level) {
                return Err(ck.err(
                    "transparency.conditions",
                    format!("no [transparency.conditions.{level}] for the level \"{level}\" of the study"),
                ));
            }
        }
        for name in self.conditions.keys() {
            if !levels.contains(name) {
                return Err(ck.err(
                    format!("transparency.conditions.{name}"),
                    format!("\"{name}\" is not a level of the study"),
                ));
            }
        }
        self.validate_robot(ck)?;
        self.validate_population(ck)?;
        for (name, a) in [
            ("learned", &self.answers.learned),
            ("expectation", &self.answers.expectation),
            ("meets", &self.answers.meets),
        ] {
            let b = format!("transparency.answers.{name}");
            for (key, v) in [
                ("bias", a.bias),
                ("solved", a.solved),
                ("contingency", a.contingency),
                ("progress", a.progress),
                ("confidence", a.confidence),
                ("length", a.length),
                ("expressiveness", a.expressiveness),
            ] {
                ck.finite(&format!("{b}.{key}"), v)?;
            }
            ck.non_negative(&format!("{b}.noise"), a.noise)?;
        }
        validate_questionnaires(ck, file)
    }
}

impl TransparencyModel {
    fn validate_robot(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let r = &self.robot;
        let b = "transparency.robot";
        if r.alpha.is_nan() || r.alpha <= 0.0 || r.alpha > 1.0 {
            return Err(ck.err(format!("{b}.alpha"), format!("the learning rate must be in (0, 1], got {}", r.alpha)));
        }
        ck.closed(&format!("{b}.gamma"), r.gamma, 0.0, 1.0)?;
        ck.probability(&format!("{b}.epsilon"), r.epsilon)?;
        ck.non_negative(&format!("{b}.q_init_scale"), r.q_init_scale)?;
        ck.magnitude(&format!("{b}.q_init_scale"), r.q_init_scale)?;
        if r.max_attempts < 1 {
            return Err(ck.err(format!("{b}.max_attempts"), "at least one attempt is needed"));
        }
        if r.max_attempts > MAX_ATTEMPTS {
            return Err(
                ck.err(format!("{b}.max_attempts"), format!("at most {MAX_ATTEMPTS} attempts, got {}", r.max_attempts))
            );
        }
        let [lo, hi] = r.reward_range;
        if !(lo < 0 && hi > 0) || lo < -crate::config::MAX_SCALE_END || hi > crate::config::MAX_SCALE_END {
            return Err(ck.err(
                format!("{b}.reward_range"),
                format!(
                    "needs [lowest, highest] with −{} ≤ lowest < 0 < highest ≤ {} (feedback emotions read its sign), got [{lo}, {hi}]",
                    crate::config::MAX_SCALE_END,
                    crate::config::MAX_SCALE_END
                ),
            ));
        }
        ck.non_negative(&format!("{b}.valence_threshold"), r.valence_threshold)?;
        for key in ["pointing_thresholds", "feedback_thresholds"] {
            let t = if key == "pointing_thresholds" { r.pointing_thresholds } else { r.feedback_thresholds };
            let f = format!("{b}.{key}");
            for (i, v) in t.iter().enumerate() {
                ck.non_negative(&format!("{f}[{i}]"), *v)?;
            }
            if t[0] >= t[1] {
                return Err(
                    ck.err(f, format!("needs [low–middle, middle–high] with the first below the second, got {t:?}"))
                );
            }
        }
        Ok(())
    }

    fn validate_population(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let p = &self.population;
        let b = "transparency.population";
        ck.probability(&format!("{b}.code_repeat_share"), p.code_repeat_share)?;
        ck.finite(&format!("{b}.empathic_concern.mean"), p.empathic_concern.mean)?;
        ck.non_negative(&format!("{b}.empathic_concern.sd"), p.empathic_concern.sd)?;

        let r = &p.rewarding;
        let br = format!("{b}.rewarding");
        for (i, g) in r.grade.iter().enumerate() {
            ck.finite(&format!("{br}.grade[{i}]"), *g)?;
        }
        ck.finite(&format!("{br}.positivity_mean"), r.positivity_mean)?;
        ck.non_negative(&format!("{br}.positivity_sd"), r.positivity_sd)?;
        ck.non_negative(&format!("{br}.noise"), r.noise)?;
        ck.open_unit(&format!("{br}.avoidance_mean"), r.avoidance_mean)?;
        ck.positive(&format!("{br}.avoidance_concentration"), r.avoidance_concentration)?;

        let e = &p.empathy;
        let be = format!("{b}.empathy");
        ck.non_negative(&format!("{be}.gain"), e.gain)?;
        for (k, v) in [("fear", e.fear), ("hope", e.hope), ("sadness", e.sadness), ("joy", e.joy)] {
            ck.non_negative(&format!("{be}.{k}"), v)?;
        }
        for (i, v) in e.intensity.iter().enumerate() {
            ck.non_negative(&format!("{be}.intensity[{i}]"), *v)?;
        }

        let s = &p.switching;
        let bs = format!("{b}.switching");
        ck.non_negative(&format!("{bs}.propensity_median"), s.propensity_median)?;
        ck.non_negative(&format!("{bs}.propensity_log_sd"), s.propensity_log_sd)?;
        ck.non_negative(&format!("{bs}.repeat_evidence"), s.repeat_evidence)?;
        ck.non_negative(&format!("{bs}.hope_evidence"), s.hope_evidence)?;
        ck.closed(&format!("{bs}.retained_bias"), s.retained_bias, 0.0, 1.0)?;

        let d = &p.demographics;
        let bd = format!("{b}.demographics");
        ck.finite(&format!("{bd}.age_mean"), d.age_mean)?;
        ck.non_negative(&format!("{bd}.age_sd"), d.age_sd)?;
        ck.non_negative(&format!("{bd}.age_min"), d.age_min)?;
        ck.finite(&format!("{bd}.age_max"), d.age_max)?;
        if !(d.age_mean > d.age_min && d.age_max > d.age_mean) {
            return Err(ck.err(
                format!("{bd}.age_mean"),
                format!("needs age_min < age_mean < age_max, got {} < {} < {}", d.age_min, d.age_mean, d.age_max),
            ));
        }
        ck.probability(&format!("{bd}.male_share"), d.male_share)?;
        ck.probability(&format!("{bd}.robot_experience_share"), d.robot_experience_share)?;
        ck.finite(&format!("{bd}.fear_of_machines.mean"), d.fear_of_machines.mean)?;
        ck.non_negative(&format!("{bd}.fear_of_machines.sd"), d.fear_of_machines.sd)?;

        let rs = &p.response_style;
        let bs = format!("{b}.response_style");
        ck.non_negative(&format!("{bs}.acquiescence_sd"), rs.acquiescence_sd)?;
        ck.positive(&format!("{bs}.extremity_mean"), rs.extremity_mean)?;
        ck.non_negative(&format!("{bs}.extremity_sd"), rs.extremity_sd)?;
        ck.non_negative(&format!("{bs}.item_noise"), rs.item_noise)?;
        Ok(())
    }
}

/// The questionnaires the model answers, with the items and scales it needs,
/// and `[analysis] items` naming EC items.
fn validate_questionnaires(ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
    let need = |name: &str| {
        file.questionnaires
            .get(name)
            .ok_or_else(|| ck.err("questionnaires", format!("the transparency model needs [questionnaires.{name}]")))
    };
    let ec = need(EC_QUESTIONNAIRE)?;
    let ids: Vec<&str> = ec.items.iter().map(|i| i.id.as_str()).collect();
    if ids != EC_ITEMS {
        return Err(ck.err(
            format!("questionnaires.{EC_QUESTIONNAIRE}.items"),
            format!("needs the seven Empathic Concern items with ids {} in this order", EC_ITEMS.join(", ")),
        ));
    }
    for (name, item, points) in [
        (LEARNED_QUESTIONNAIRE, LEARNED_ITEM, Some(3)),
        (EXPECTATION_QUESTIONNAIRE, EXPECTATION_ITEM, Some(2)),
        (MEETS_QUESTIONNAIRE, MEETS_ITEM, None),
        (ATTITUDE_QUESTIONNAIRE, FEAR_ITEM, None),
    ] {
        let q = need(name)?;
        if q.items.len() != 1 || q.items[0].id != item {
            return Err(
                ck.err(format!("questionnaires.{name}.items"), format!("needs exactly one item, with id \"{item}\""))
            );
        }
        if let Some(k) = points {
            if q.scale[1] - q.scale[0] + 1 != k {
                return Err(ck.err(
                    format!("questionnaires.{name}.scale"),
                    format!("needs {k} answer options, got {:?}", q.scale),
                ));
            }
        }
    }
    for (i, item) in file.analysis.items.iter().enumerate() {
        if !EC_ITEMS.contains(&item.as_str()) {
            return Err(ck.err(
                format!("analysis.items[{i}]"),
                format!("\"{item}\" is not a scored item column of the participants table ({})", EC_ITEMS.join(", ")),
            ));
        }
    }
    Ok(())
}
