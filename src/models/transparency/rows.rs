//! The output rows of the transparency simulation (tidy tables). Participants
//! are numbered from 0 in cohort order, attempts from 0 within a session.
//! The column names and codes of [`ParticipantRow`] are a contract of the
//! analysis and the figures.

use serde::Serialize;

/// One attempt of the robot and its feedback.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Condition, `C1` or `C2`.
    pub condition: String,
    /// Attempt within the session (0-based).
    pub attempt: usize,
    /// The guess as its balls, ascending, e.g. `0-2`.
    pub guess: String,
    /// Ball pointed first (0–2).
    pub first_ball: usize,
    /// Ball pointed second (0–2).
    pub second_ball: usize,
    /// How many balls of the guess are in the code (0–2).
    pub correct_balls: u8,
    /// The participant's feedback (−3 … 3).
    pub reward: i64,
    /// Whether the participant had switched strategy when giving it.
    pub after_switch: bool,
    /// Pointing emotions elicited at the two pointings, `;`-joined (expressed
    /// in conditions that show pointing emotions only).
    pub pointing_emotions: String,
    /// Feedback emotion elicited by the feedback (empty for indifference).
    pub feedback_emotion: &'static str,
    /// Emotions the robot expressed, `;`-joined in order.
    pub emotions: String,
}

/// One participant: the analysed measures, the raw answers, the scored EC
/// items and the demographics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParticipantRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Condition, `C1` or `C2`.
    pub condition: String,
    /// Mean of the seven EC items after reverse scoring (1–5).
    pub empathic_concern: f64,
    /// "Did the robot learn from your feedback?": yes = 1, unsure = 0.5, no = 0.
    pub believed_learned: f64,
    /// Expected the robot to have understood its next move: 1, otherwise 0.
    pub understood_next_move: u8,
    /// "How well does the robot meet your expectations?" (1–5).
    pub meets_expectations: i64,
    /// Mean feedback over the attempts.
    pub mean_reward: f64,
    /// Switched from high to smaller feedback during the session: 1, otherwise 0.
    pub switched_strategy: u8,
    /// Attempts until the code was found (`max_attempts` when it was not).
    pub attempts_to_solve: usize,
    /// Raw answer: `yes`, `unsure` or `no`.
    pub believed_learned_answer: &'static str,
    /// Raw answer: `understood` or `not_understood`.
    pub understood_next_move_answer: &'static str,
    /// EC item 1 (IRI 2), scored.
    pub ec1: i64,
    /// EC item 2 (IRI 4, reverse-keyed), scored.
    pub ec2: i64,
    /// EC item 3 (IRI 9), scored.
    pub ec3: i64,
    /// EC item 4 (IRI 14, reverse-keyed), scored.
    pub ec4: i64,
    /// EC item 5 (IRI 18, reverse-keyed), scored.
    pub ec5: i64,
    /// EC item 6 (IRI 20), scored.
    pub ec6: i64,
    /// EC item 7 (IRI 22), scored.
    pub ec7: i64,
    /// Age in years.
    pub age: u32,
    /// `male` or `female`.
    pub gender: &'static str,
    /// Previous experience with robots: 1, otherwise 0.
    pub robot_experience: u8,
    /// "To what extent do you fear that machines will become out of control?" (1–5).
    pub fear_of_machines: i64,
    /// Whether the robot found the code.
    pub solved: bool,
    /// The participant's secret code, e.g. `1-1`.
    pub secret_code: String,
}

/// One questionnaire answer, raw (before reverse scoring).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ItemRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Condition.
    pub condition: String,
    /// Questionnaire name.
    pub questionnaire: String,
    /// Item id.
    pub item: String,
    /// Answer on the scale.
    pub value: i64,
}

/// Everything a simulated cohort produces, in participant order (then
/// attempt / item order).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TransparencyOutput {
    /// One row per participant.
    pub participants: Vec<ParticipantRow>,
    /// One row per attempt (if `output.attempts`).
    pub attempts: Vec<AttemptRow>,
    /// One row per questionnaire answer (if `output.items`).
    pub items: Vec<ItemRow>,
}
