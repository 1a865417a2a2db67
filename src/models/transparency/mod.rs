//! Study 2, `transparency`: cohorts of virtual participants teaching a
//! Mastermind code to a robot that expresses emotions about its learning
//! (*Transparent Interactive Reinforcement Learning using Emotional
//! Behaviours*), between participants: C1 shows
//! feedback emotions only, C2 feedback and pointing emotions.
//!
//! - [`decoder`]: the Mastermind decoder of section 3.4 (states, eqs 6–7);
//! - emotions: pointing and feedback emotions (sections 3.1–3.2, tables 1–2),
//!   in [`crate::sim::emotions`];
//! - [`participant`]: traits, the empathy-biased feedback, strategy switching;
//! - [`session`]: one teaching session, attempt by attempt;
//! - [`questionnaire`]: EC, fear of machines and the post-questionnaire;
//! - [`rows`]: the output tables; [`labels`]: their measures' labels and units;
//! - [`config`]: the `[transparency]` table of the study file;
//! - [`model`]: the model as the rest of the program sees it
//!   ([`crate::models::StudyModel`]: tables, report figures, power cohorts).
//!
//! Random streams (see [`crate::sim::engine`]): participant `p`'s condition
//! comes from the permuted-block allocation ([`permuted_block`]), their traits
//! and pre-session answers (EC items, fear of machines) from stream
//! `(seed, p, TRAITS_STREAM)`, the session (robot initialisation and
//! exploration, feedback noise, switches) and the post-questionnaire from
//! stream `(seed, p, 0)`. Traits and EC answers therefore do not depend on
//! the condition.

pub mod config;
pub mod decoder;
pub mod labels;
pub mod model;
pub mod participant;
pub mod questionnaire;
pub mod rows;
pub mod session;
pub mod shipped;

use config::{
    ConditionConfig, OutputConfig, TransparencyModel, ATTITUDE_QUESTIONNAIRE, EC_QUESTIONNAIRE,
    EXPECTATION_QUESTIONNAIRE, LEARNED_QUESTIONNAIRE, MEETS_QUESTIONNAIRE,
};
use crate::config::StudyFile;
use crate::sim::engine::{self, permuted_block, stream_rng, CohortModel, TRAITS_STREAM};
use crate::sim::footprint::Footprint;
use crate::sim::questionnaire::ResolvedQuestionnaire;
use crate::sim::SimError;

use decoder::{label, DecoderParams};
use crate::sim::emotions::Thresholds;
use participant::{PopulationModel, Traits};
use questionnaire::{answer_scale, answer_single, SessionView};
pub use rows::{AttemptRow, ItemRow, ParticipantRow, TransparencyOutput};
use session::{run_session, SessionContext};

/// The model's name: `[study] model = "transparency"` selects it, `[transparency]` is its table.
pub const NAME: &str = "transparency";

/// A transparency study resolved for simulation.
#[derive(Debug, Clone)]
pub struct TransparencyStudy {
    /// The `[transparency]` table.
    pub model: TransparencyModel,
    /// `study.seed`.
    pub seed: u64,
    /// `study.n`.
    pub n: usize,
    /// The conditions (study levels), in allocation-group order.
    pub conditions: Vec<String>,
    /// What the robot expresses in each condition.
    pub shows: Vec<ConditionConfig>,
    /// The emotion thresholds.
    pub thresholds: Thresholds,
    /// The learner's parameters.
    pub decoder: DecoderParams,
    /// The population with its distributions.
    pub population: PopulationModel,
    /// The Empathic Concern items.
    pub empathic_concern: ResolvedQuestionnaire,
    /// "Did the robot learn from your feedback?"
    pub learned: ResolvedQuestionnaire,
    /// "What was your expectation of the robot after your feedback?"
    pub expectation: ResolvedQuestionnaire,
    /// "How well does the robot meet your expectations?"
    pub meets: ResolvedQuestionnaire,
    /// The fear-of-machines item.
    pub attitude: ResolvedQuestionnaire,
}

impl TransparencyStudy {
    /// Resolves a study file whose model is `transparency` (validating it
    /// again, so a file changed after [`crate::models::parse_study`] is
    /// checked too).
    ///
    /// A parameter that passes the range checks but that no distribution of the model
    /// accepts (e.g. an age distribution with sd 0) is reported like a study-file error,
    /// with the field and its line ([`crate::sim::located`]); `study validate` builds the
    /// study the same way, so it accepts exactly the files `study run` accepts.
    pub fn from_file(file: &StudyFile) -> Result<Self, SimError> {
        Self::resolve(file).map_err(|e| crate::sim::located(file, e))
    }

    fn resolve(file: &StudyFile) -> Result<Self, SimError> {
        if file.study.model != NAME {
            return Err(SimError::WrongModel { expected: NAME, found: file.study.model.clone() });
        }
        file.validate()?;
        let missing = |what: &str| SimError::Parameter { field: what.to_string(), message: "missing".into() };
        let model = file.model_table::<TransparencyModel>().cloned().ok_or_else(|| missing(NAME))?;
        let conditions = file.study.conditions.levels.clone();
        let shows = conditions
            .iter()
            .map(|c| model.conditions.get(c).copied().ok_or_else(|| missing(&format!("transparency.conditions.{c}"))))
            .collect::<Result<Vec<_>, _>>()?;
        let q = |name: &str| {
            file.questionnaires
                .get(name)
                .map(|q| ResolvedQuestionnaire::new(name, q))
                .ok_or_else(|| missing(&format!("questionnaires.{name}")))
        };
        let r = &model.robot;
        Ok(TransparencyStudy {
            seed: file.study.seed,
            n: file.study.n,
            thresholds: Thresholds {
                valence: r.valence_threshold,
                pointing: r.pointing_thresholds,
                feedback: r.feedback_thresholds,
            },
            decoder: DecoderParams { alpha: r.alpha, gamma: r.gamma, epsilon: r.epsilon },
            population: PopulationModel::new(&model.population)?,
            empathic_concern: q(EC_QUESTIONNAIRE)?,
            learned: q(LEARNED_QUESTIONNAIRE)?,
            expectation: q(EXPECTATION_QUESTIONNAIRE)?,
            meets: q(MEETS_QUESTIONNAIRE)?,
            attitude: q(ATTITUDE_QUESTIONNAIRE)?,
            conditions,
            shows,
            model,
        })
    }

    /// The condition index of participant `p` in a cohort seeded with `seed`.
    pub fn condition_of(&self, seed: u64, p: usize) -> usize {
        // The block size was validated as a positive multiple of the number
        // of conditions, so `permuted_block` returns a group.
        permuted_block(seed, p, self.conditions.len(), self.model.allocation.block_size)
            .unwrap_or(p % self.conditions.len().max(1))
    }

    /// The cells of output one participant produces (see
    /// [`crate::sim::footprint`]): the participants row, at most
    /// `max_attempts` attempts and the answers, as the output settings ask.
    pub fn footprint(&self) -> Footprint {
        let output = &self.model.output;
        let mut fixed = PARTICIPANT_COLUMNS;
        if output.attempts {
            fixed += self.model.robot.max_attempts as u64 * ATTEMPT_COLUMNS;
        }
        if output.items {
            // the Empathic Concern items and one answer to each of four single questions
            fixed += (self.empathic_concern.items.len() as u64 + 4) * ITEM_COLUMNS;
        }
        Footprint { fixed_cells: fixed, cells_per_episode: 0, episodes: 1, per_episode_note: "" }
    }

    /// The output settings.
    pub fn output(&self) -> &OutputConfig {
        &self.model.output
    }

    /// Changes which tables are produced.
    pub fn set_output(&mut self, output: OutputConfig) {
        self.model.output = output;
    }
}

/// Columns of the output tables (checked against the row structs by a test).
const PARTICIPANT_COLUMNS: u64 = 24;
const ATTEMPT_COLUMNS: u64 = 12;
const ITEM_COLUMNS: u64 = 5;

/// One participant's rows.
#[derive(Debug, Clone)]
pub struct ParticipantOutput {
    /// Their measures, answers and demographics.
    pub participant: ParticipantRow,
    /// Their attempts.
    pub attempts: Vec<AttemptRow>,
    /// Their raw answers.
    pub items: Vec<ItemRow>,
}

impl CohortModel for TransparencyStudy {
    type Participant = ParticipantOutput;

    fn simulate_participant(&self, seed: u64, index: usize) -> Result<ParticipantOutput, SimError> {
        Ok(simulate_participant(self, seed, index))
    }
}

/// Simulates `n` participants of `study` seeded with `seed` (use
/// `study.seed` and `study.n` for the study file's values), on `threads`
/// threads (a local pool) or the current pool (`None`). The output is the
/// same for any thread count.
///
/// Errors: [`SimError::InvalidArgument`] for n = 0 or threads = 0,
/// [`SimError::Pool`] for too many threads or a pool that cannot be built.
pub fn simulate(
    study: &TransparencyStudy,
    seed: u64,
    n: usize,
    threads: Option<usize>,
) -> Result<TransparencyOutput, SimError> {
    if n == 0 {
        return Err(SimError::InvalidArgument("n must be at least 1".into()));
    }
    simulate_range(study, seed, 0..n, threads)
}

/// Simulates the participants `range` of the cohort seeded with `seed`
/// ([`simulate`] of a slice: their rows are the ones they have in the whole
/// cohort's tables, in participant order).
pub fn simulate_range(
    study: &TransparencyStudy,
    seed: u64,
    range: std::ops::Range<usize>,
    threads: Option<usize>,
) -> Result<TransparencyOutput, SimError> {
    let parts = engine::simulate_cohort_range(study, seed, range, threads)?;
    let mut out = TransparencyOutput::default();
    out.participants.reserve(parts.len());
    out.attempts.reserve(parts.iter().map(|p| p.attempts.len()).sum());
    out.items.reserve(parts.iter().map(|p| p.items.len()).sum());
    for p in parts {
        out.participants.push(p.participant);
        out.attempts.extend(p.attempts);
        out.items.extend(p.items);
    }
    Ok(out)
}

fn joined(names: impl Iterator<Item = &'static str>) -> String {
    let mut s = String::new();
    for n in names {
        if !s.is_empty() {
            s.push(';');
        }
        s.push_str(n);
    }
    s
}

/// Simulates participant `p` (see the module docs for the streams).
pub fn simulate_participant(study: &TransparencyStudy, seed: u64, p: usize) -> ParticipantOutput {
    let m = &study.model;
    let pop = &m.population;
    let item_noise = pop.response_style.item_noise;
    let ci = study.condition_of(seed, p);
    let condition = study.conditions.get(ci).cloned().unwrap_or_default();
    let pid = p as u64;

    // Before the session: traits, EC items, fear of machines.
    let mut trng = stream_rng(seed, pid, TRAITS_STREAM);
    let traits = Traits::draw(&study.population, study.empathic_concern.scale, &mut trng);
    let ecq = &study.empathic_concern;
    let mut ec_raw = Vec::with_capacity(ecq.items.len());
    answer_scale(ecq, traits.empathic_concern, &traits.style, item_noise, &mut trng, &mut ec_raw);
    let fear = answer_single(
        &study.attitude,
        traits.fear_of_machines - study.attitude.scale.midpoint(),
        0.0,
        &traits.style,
        item_noise,
        &mut trng,
    );

    // The session and the post-questionnaire.
    let mut rng = stream_rng(seed, pid, 0);
    let shows =
        study.shows.get(ci).copied().unwrap_or(ConditionConfig { pointing_emotions: false, feedback_emotions: false });
    let ctx = SessionContext {
        robot: &m.robot,
        thresholds: study.thresholds,
        decoder: study.decoder,
        shows,
        population: pop,
    };
    let session = run_session(&ctx, &traits, &mut rng);
    let view = SessionView::new(&session);
    let cap = m.robot.max_attempts;
    let a = &m.answers;
    let learned = answer_single(
        &study.learned,
        view.latent(&a.learned, cap),
        a.learned.noise,
        &traits.style,
        item_noise,
        &mut rng,
    );
    let expectation = answer_single(
        &study.expectation,
        view.latent(&a.expectation, cap),
        a.expectation.noise,
        &traits.style,
        item_noise,
        &mut rng,
    );
    let meets =
        answer_single(&study.meets, view.latent(&a.meets, cap), a.meets.noise, &traits.style, item_noise, &mut rng);

    let learned_level = learned - study.learned.scale.min;
    let (believed_learned, believed_learned_answer) = match learned_level {
        0 => (0.0, "no"),
        1 => (0.5, "unsure"),
        _ => (1.0, "yes"),
    };
    let understood = expectation > study.expectation.scale.min;
    let scored: Vec<i64> = ec_raw.iter().zip(&ecq.reverse).map(|(&v, &r)| ecq.scale.score(v, r)).collect();
    let ec = |i: usize| scored.get(i).copied().unwrap_or(0);

    let mut out = ParticipantOutput {
        participant: ParticipantRow {
            participant: p,
            condition: condition.clone(),
            empathic_concern: ecq.composite_score(&ec_raw),
            believed_learned,
            understood_next_move: u8::from(understood),
            meets_expectations: meets,
            mean_reward: session.mean_reward(),
            switched_strategy: u8::from(session.switched_at.is_some()),
            attempts_to_solve: session.attempts.len(),
            believed_learned_answer,
            understood_next_move_answer: if understood { "understood" } else { "not_understood" },
            ec1: ec(0),
            ec2: ec(1),
            ec3: ec(2),
            ec4: ec(3),
            ec5: ec(4),
            ec6: ec(5),
            ec7: ec(6),
            age: traits.age,
            gender: if traits.male { "male" } else { "female" },
            robot_experience: u8::from(traits.robot_experience),
            fear_of_machines: fear,
            solved: session.solved,
            secret_code: label(traits.code),
        },
        attempts: Vec::new(),
        items: Vec::new(),
    };
    if m.output.attempts {
        out.attempts = session
            .attempts
            .iter()
            .enumerate()
            .map(|(t, at)| AttemptRow {
                participant: p,
                condition: condition.clone(),
                attempt: t,
                guess: label(at.guess),
                first_ball: at.first,
                second_ball: at.second,
                correct_balls: at.correct,
                reward: at.reward,
                after_switch: at.after_switch,
                pointing_emotions: joined(at.pointing.iter().map(|e| e.name())),
                feedback_emotion: at.feedback.map_or("", |e| e.name()),
                emotions: joined(at.expressed.iter().map(|e| e.name())),
            })
            .collect();
    }
    if m.output.items {
        let mut push = |q: &ResolvedQuestionnaire, answers: &[i64]| {
            for (item, &value) in q.items.iter().zip(answers) {
                out.items.push(ItemRow {
                    participant: p,
                    condition: condition.clone(),
                    questionnaire: q.name.clone(),
                    item: item.clone(),
                    value,
                });
            }
        };
        push(ecq, &ec_raw);
        push(&study.attitude, &[fear]);
        push(&study.learned, &[learned]);
        push(&study.expectation, &[expectation]);
        push(&study.meets, &[meets]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields<T: serde::Serialize>(row: &T) -> u64 {
        serde_json::to_value(row).ok().and_then(|v| v.as_object().map(|o| o.len() as u64)).unwrap_or(0)
    }

    #[test]
    fn the_footprint_bounds_the_cells_a_participant_writes() {
        let text = include_str!("../../../studies/transparency.toml");
        let file = crate::models::parse_study(text, std::path::Path::new("studies/transparency.toml")).expect("parses");
        let study = TransparencyStudy::from_file(&file).expect("resolves");
        let f = study.footprint();
        for p in 0..20 {
            let out = simulate_participant(&study, 3, p);
            assert_eq!(fields(&out.participant), PARTICIPANT_COLUMNS);
            let attempts = out.attempts.first().map_or(0, fields) * out.attempts.len() as u64;
            let items = out.items.first().map_or(0, fields) * out.items.len() as u64;
            if let Some(a) = out.attempts.first() {
                assert_eq!(fields(a), ATTEMPT_COLUMNS);
            }
            assert_eq!(out.items.len() as u64 * ITEM_COLUMNS, items);
            let exact = PARTICIPANT_COLUMNS + attempts + items;
            assert!(f.fixed_cells >= exact, "participant {p}: {} < {exact}", f.fixed_cells);
        }
    }
}
