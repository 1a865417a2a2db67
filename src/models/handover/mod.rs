//! Study 1, `handover`: cohorts of virtual participants co-learning a
//! handover with a Q-learning robot of four personalities (Dolfin 2025).
//!
//! - [`robot`]: the phase-based Q-learner (states, actions, rewards, replay);
//! - [`participant`]: the virtual participant (timing, strategies,
//!   adaptation, carry-over);
//! - [`interaction`]: one episode, its outcome and observable events;
//! - [`questionnaire`]: fluency and perceived-personality answers;
//! - [`metrics`]: the run metrics of section IV-C;
//! - [`rows`]: the output tables; [`labels`]: their measures' labels and units;
//! - [`config`]: the `[handover]` table of the study file;
//! - [`shipped`]: the shipped study file `studies/handover.toml`;
//! - [`model`]: the model as the rest of the program sees it
//!   ([`crate::models::StudyModel`]: tables, report figures, power cohorts).
//!
//! Random streams (see [`crate::sim::engine`]): participant `p`'s traits come
//! from stream `(seed, p, TRAITS_STREAM)`, their run at position `r` of the
//! sequence (0 = baseline) from stream `(seed, p, r)`: the robot's Q-table
//! initialisation and exploration, the secondary-task times, the
//! participant's adaptation and the questionnaire answers of that run.

pub mod config;
pub mod interaction;
pub mod labels;
pub mod metrics;
pub mod model;
pub mod participant;
pub mod questionnaire;
pub mod robot;
pub mod rows;
pub mod shipped;

use config::{
    FirstSnapshot, HandoverModel, OutputConfig, QTableEntries, QTableLifetime, QTableSnapshots, RobotStrategy, FLUENCY_QUESTIONNAIRE,
    PERCEPTION_QUESTIONNAIRE,
};
use crate::config::StudyFile;
use crate::sim::engine::{self, stream_rng, CohortModel, TRAITS_STREAM};
use crate::sim::footprint::Footprint;
use crate::sim::learner::QTable;
use crate::sim::policy_metrics::{self, snapshot_metrics_on};
use crate::sim::SimError;

use interaction::{event, run_episode, EpisodeContext};
use participant::{Participant, PopulationModel};
use questionnaire::{answer_fluency, answer_perception, ResolvedQuestionnaire, RunExperience};
use robot::{Rewards, Robot, RobotParams};
pub use rows::{EpisodeMetricRow, EpisodeRow, HandoverOutput, ItemRow, ParticipantRow, QTableRow, RunRow, ScoreRow};

/// The model's name: `[study] model = "handover"` selects it, `[handover]` is its table.
pub const NAME: &str = "handover";

/// A handover study resolved for simulation: the study file's model with
/// names turned into indices and distributions built.
#[derive(Debug, Clone)]
pub struct HandoverStudy {
    /// The `[handover]` table.
    pub model: HandoverModel,
    /// `study.seed`.
    pub seed: u64,
    /// `study.n`.
    pub n: usize,
    /// `study.episodes`.
    pub episodes: usize,
    /// Personality names, indexed as in `sequences`.
    pub personalities: Vec<String>,
    /// Robot parameters per personality.
    pub robots: Vec<RobotParams>,
    /// Sequences of personality indices (baseline first), one per Latin-square row.
    pub sequences: Vec<Vec<usize>>,
    /// Index of `perception.reference`.
    pub reference: usize,
    /// The population with its distributions.
    pub population: PopulationModel,
    /// The fluency questionnaire.
    pub fluency: ResolvedQuestionnaire,
    /// Which fluency items get the improvement term.
    pub improvement_items: Vec<bool>,
    /// The perceived-personality questionnaire.
    pub perception: ResolvedQuestionnaire,
    /// Index of the patient–impatient item in `perception`.
    pub patient_impatient_item: usize,
    /// Index of the leader–follower item in `perception`.
    pub leader_follower_item: usize,
    rewards: Rewards,
}

impl HandoverStudy {
    /// Resolves a study file whose model is `handover` (validating it again,
    /// so a file changed after [`crate::models::parse_study`] is checked
    /// too).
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
        let model = file.model_table::<HandoverModel>().cloned().ok_or_else(|| missing(NAME))?;
        let c = &file.study.conditions;
        let mut personalities: Vec<String> = Vec::new();
        if let Some(b) = &c.baseline {
            personalities.push(b.clone());
        }
        personalities.extend(c.levels.iter().cloned());
        for name in model.personalities.keys() {
            if !personalities.contains(name) {
                personalities.push(name.clone());
            }
        }
        let robots = personalities
            .iter()
            .map(|p| {
                model
                    .personalities
                    .get(p)
                    .map(RobotParams::new)
                    .ok_or_else(|| missing(&format!("handover.personalities.{p}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let index = |name: &str| personalities.iter().position(|p| p == name);
        let rows = c.latin_square.clone().unwrap_or_else(|| vec![c.levels.clone()]);
        let mut sequences = Vec::with_capacity(rows.len());
        for row in &rows {
            let mut seq = Vec::with_capacity(row.len() + 1);
            if let Some(b) = &c.baseline {
                seq.push(index(b).ok_or_else(|| missing("study.conditions.baseline"))?);
            }
            for l in row {
                seq.push(index(l).ok_or_else(|| missing(&format!("handover.personalities.{l}")))?);
            }
            sequences.push(seq);
        }
        let reference = index(&model.perception.reference).ok_or_else(|| missing("handover.perception.reference"))?;
        let fq = file.questionnaires.get(FLUENCY_QUESTIONNAIRE).ok_or_else(|| missing("questionnaires.fluency"))?;
        let pq =
            file.questionnaires.get(PERCEPTION_QUESTIONNAIRE).ok_or_else(|| missing("questionnaires.perception"))?;
        let fluency = ResolvedQuestionnaire::new(FLUENCY_QUESTIONNAIRE, fq);
        let perception = ResolvedQuestionnaire::new(PERCEPTION_QUESTIONNAIRE, pq);
        let mut improvement_items = vec![false; fluency.items.len()];
        for (name, idx) in &fluency.categories {
            if *name == model.fluency.improvement_category {
                for &i in idx {
                    improvement_items[i] = true;
                }
            }
        }
        let patient_impatient_item = perception
            .item(config::PATIENT_IMPATIENT_ITEM)
            .ok_or_else(|| missing("questionnaires.perception.items.patient_impatient"))?;
        let leader_follower_item = perception
            .item(config::LEADER_FOLLOWER_ITEM)
            .ok_or_else(|| missing("questionnaires.perception.items.leader_follower"))?;
        Ok(HandoverStudy {
            population: PopulationModel::new(&model.population)?,
            rewards: Rewards::new(&model.reward),
            seed: file.study.seed,
            n: file.study.n,
            episodes: file.study.episodes,
            personalities,
            robots,
            sequences,
            reference,
            fluency,
            improvement_items,
            perception,
            patient_impatient_item,
            leader_follower_item,
            model,
        })
    }

    /// The sequence of personality indices of participant `p`.
    pub fn sequence(&self, p: usize) -> &[usize] {
        if self.sequences.is_empty() {
            &[]
        } else {
            &self.sequences[p % self.sequences.len()]
        }
    }

    /// The cells of output one participant produces (see
    /// [`crate::sim::footprint`]): per run a runs row, the questionnaires'
    /// items and about as many scores, a snapshot of the Q-table after the
    /// run or after every episode, and per episode an episodes and an
    /// episode-metrics row, each only if the output settings ask for it.
    pub fn footprint(&self) -> Footprint {
        let output = &self.model.output;
        let runs = self.sequences.iter().map(Vec::len).max().unwrap_or(0) as u64;
        let space = robot::phase_space();
        let entries = match output.qtable_entries {
            QTableEntries::All => (robot::N_STATES * robot::N_ACTIONS) as u64,
            QTableEntries::Valid => {
                space.phase_of_state.iter().map(|&phase| space.actions_of_phase[phase].len() as u64).sum()
            }
        };
        let snapshot = entries * QTABLE_COLUMNS;
        let items = (self.fluency.items.len() + self.perception.items.len()) as u64;
        let mut fixed = PARTICIPANT_COLUMNS + runs * RUN_COLUMNS;
        if output.items {
            fixed += runs * items * (ITEM_COLUMNS + SCORE_COLUMNS);
        }
        let mut per_episode = 0;
        if output.episodes {
            per_episode += EPISODE_COLUMNS;
        }
        if output.episode_metrics {
            per_episode += EPISODE_METRIC_COLUMNS;
        }
        let mut note = "";
        match output.qtables {
            QTableSnapshots::None => {}
            QTableSnapshots::Final => fixed += runs * snapshot,
            QTableSnapshots::EveryEpisode => {
                per_episode += snapshot;
                note = "qtables = \"every_episode\" keeps a Q-table snapshot per episode; \"final\" keeps one per run";
            }
        }
        Footprint {
            fixed_cells: fixed,
            cells_per_episode: runs * per_episode,
            episodes: self.episodes as u64,
            per_episode_note: note,
        }
    }

    /// The output settings.
    pub fn output(&self) -> &OutputConfig {
        &self.model.output
    }

    /// Changes which tables are produced (e.g. only runs for large batches).
    pub fn set_output(&mut self, output: OutputConfig) {
        self.model.output = output;
    }

    fn context(&self) -> EpisodeContext<'_> {
        EpisodeContext {
            task: &self.model.task,
            interaction: &self.model.interaction,
            arrival_wait_weight: self.model.population.patience.arrival_wait_weight,
        }
    }
}

/// Columns of the output tables (checked against the row structs by a test).
const PARTICIPANT_COLUMNS: u64 = 12;
const RUN_COLUMNS: u64 = 14;
const EPISODE_COLUMNS: u64 = 22;
const EPISODE_METRIC_COLUMNS: u64 = 7;
const ITEM_COLUMNS: u64 = 5;
const SCORE_COLUMNS: u64 = 5;
const QTABLE_COLUMNS: u64 = 6;

/// One participant's rows.
#[derive(Debug, Clone, Default)]
pub struct ParticipantOutput {
    /// Their traits.
    pub participant: Option<ParticipantRow>,
    /// Their episodes.
    pub episodes: Vec<EpisodeRow>,
    /// Their runs.
    pub runs: Vec<RunRow>,
    /// Their answers.
    pub items: Vec<ItemRow>,
    /// Their scores.
    pub scores: Vec<ScoreRow>,
    /// Their Q-table metrics.
    pub episode_metrics: Vec<EpisodeMetricRow>,
    /// Their Q-table snapshots.
    pub qtables: Vec<QTableRow>,
}

impl CohortModel for HandoverStudy {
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
    study: &HandoverStudy,
    seed: u64,
    n: usize,
    threads: Option<usize>,
) -> Result<HandoverOutput, SimError> {
    if n == 0 {
        return Err(SimError::InvalidArgument("n must be at least 1".into()));
    }
    simulate_range(study, seed, 0..n, threads)
}

/// Simulates the participants `range` of the cohort seeded with `seed`
/// ([`simulate`] of a slice: their rows are the ones they have in the whole
/// cohort's tables, in participant order).
pub fn simulate_range(
    study: &HandoverStudy,
    seed: u64,
    range: std::ops::Range<usize>,
    threads: Option<usize>,
) -> Result<HandoverOutput, SimError> {
    let parts = engine::simulate_cohort_range(study, seed, range, threads)?;
    let mut out = HandoverOutput::default();
    let total = |f: fn(&ParticipantOutput) -> usize| parts.iter().map(f).sum::<usize>();
    out.participants.reserve(parts.len());
    out.episodes.reserve(total(|p| p.episodes.len()));
    out.runs.reserve(total(|p| p.runs.len()));
    out.items.reserve(total(|p| p.items.len()));
    out.scores.reserve(total(|p| p.scores.len()));
    out.episode_metrics.reserve(total(|p| p.episode_metrics.len()));
    out.qtables.reserve(total(|p| p.qtables.len()));
    for p in parts {
        out.participants.extend(p.participant);
        out.episodes.extend(p.episodes);
        out.runs.extend(p.runs);
        out.items.extend(p.items);
        out.scores.extend(p.scores);
        out.episode_metrics.extend(p.episode_metrics);
        out.qtables.extend(p.qtables);
    }
    Ok(out)
}

fn push_qtable(
    out: &mut Vec<QTableRow>,
    p: usize,
    personality: &str,
    episode: usize,
    q: &QTable,
    entries: QTableEntries,
) {
    for s in 0..q.n_states() {
        for a in 0..q.n_actions() {
            if entries == QTableEntries::All || q.is_valid(s, a) {
                out.push(QTableRow {
                    participant: p,
                    personality: personality.to_string(),
                    episode,
                    state: s,
                    action: a,
                    q: q.get(s, a),
                });
            }
        }
    }
}

/// Simulates participant `p` (see the module docs for the streams).
pub fn simulate_participant(study: &HandoverStudy, seed: u64, p: usize) -> ParticipantOutput {
    let m = &study.model;
    let output = &m.output;
    let ctx = study.context();
    let pid = p as u64;
    let mut trng = stream_rng(seed, pid, TRAITS_STREAM);
    let mut person = Participant::draw(&study.population, m.fluency.attitude_sd, &mut trng);
    let seq = study.sequence(p);
    let episodes = study.episodes;
    let mut out = ParticipantOutput::default();
    let first = person.strategy.labels();
    out.participant = Some(ParticipantRow {
        participant: p,
        sequence: seq.iter().map(|&i| study.personalities[i].as_str()).collect::<Vec<_>>().join(";"),
        skill: person.traits.skill,
        insertion_mean: person.traits.insertion_mean,
        drain_mean: person.traits.drain_mean,
        patience: person.traits.patience,
        switcher: person.traits.switcher,
        adaptability: person.traits.adaptability,
        acquiescence: person.traits.style.acquiescence,
        extremity: person.traits.style.extremity,
        attitude: person.traits.attitude,
        first_strategy: format!("{}-{}-{}", first[0], first[1], first[2]),
    });
    if output.episodes {
        out.episodes.reserve(seq.len() * episodes);
    }
    let mut keys: Vec<u32> = Vec::with_capacity(episodes);
    let mut ep_metrics: [Vec<f64>; 4] = Default::default();
    let mut answers: Vec<i64> = Vec::with_capacity(study.fluency.items.len());
    let rs = &m.population.response_style;
    let mut carried: Option<QTable> = None;
    for (order, &pi) in seq.iter().enumerate() {
        let name = &study.personalities[pi];
        let params = &study.robots[pi];
        let mut rng = stream_rng(seed, pid, order as u64);
        person.start_run(
            order,
            m.population.adaptation.carry_over,
            m.population.secondary_task.run_pace_log_sd,
            &mut rng,
        );
        let mut robot = Robot::new(
            params.clone(),
            study.rewards.clone(),
            m.robot.q_init_scale,
            m.robot.home_orientation,
            m.robot.action_selection,
            &mut rng,
        );
        // The fresh table is drawn either way, so a carried table leaves every
        // later draw of the run where it was.
        if let Some(q) = carried.take() {
            robot = Robot::with_table(q, params.clone(), study.rewards.clone(), m.robot.home_orientation);
        }
        let mut prev = robot.q().clone();
        keys.clear();
        ep_metrics.iter_mut().for_each(Vec::clear);
        let mut exp = RunExperience { episodes, ..RunExperience::default() };
        let mut cumulative = 0.0;
        for e in 0..episodes {
            let plan = person.plan_episode(&study.population, m.interaction.busy_touch, &mut rng);
            let epsilon = robot.epsilon();
            let res = run_episode(&mut robot, &plan, ctx, &mut rng);
            let sm = snapshot_metrics_on(&prev, robot.q(), m.metrics.softmax_temperature, m.metrics.scope, m.metrics.measured_on);
            prev.clone_from(robot.q());
            // Convergence and consistency compare consecutive snapshots: the
            // table after the first episode has no predecessor unless the
            // run's starting table counts as a snapshot.
            let paired = e > 0 || m.metrics.first_snapshot == FirstSnapshot::RunStart;
            ep_metrics[0].push(sm.entropy);
            ep_metrics[1].push(sm.qgap);
            if paired {
                ep_metrics[2].push(sm.convergence);
                ep_metrics[3].push(sm.action_consistency);
            }
            let robot_part = match m.metrics.robot_strategy {
                RobotStrategy::Policy => res.robot_policy,
                RobotStrategy::Actions => res.robot_actions,
            };
            let key = metrics::joint_key(&plan.strategy, robot_part);
            let changed = keys.last().is_some_and(|&k| k != key);
            keys.push(key);
            cumulative += res.reward();
            let success = res.success();
            if success {
                exp.successes += 1;
                if e < episodes / 2 {
                    exp.successes_first_half += 1;
                } else {
                    exp.successes_second_half += 1;
                }
            }
            exp.drops += usize::from(res.events.has(event::ROBOT_DROPS_OBJECT));
            exp.forced += usize::from(res.forced);
            exp.misaligned += usize::from(res.events.has(event::MISALIGNMENT));
            exp.leads += usize::from(res.leads.0);
            exp.lead_opportunities += usize::from(res.leads.1);
            if output.episodes {
                let h = plan.strategy.labels();
                out.episodes.push(EpisodeRow {
                    participant: p,
                    order,
                    personality: name.clone(),
                    episode: e,
                    epsilon,
                    human_phase1: h[0],
                    human_phase2: h[1],
                    human_phase3: h[2],
                    robot_phase1: res.robot_actions[0],
                    robot_phase2: res.robot_actions[1],
                    robot_phase3: res.robot_actions[2],
                    robot_policy_phase1: res.robot_policy[0],
                    robot_policy_phase2: res.robot_policy[1],
                    robot_policy_phase3: res.robot_policy[2],
                    joint_strategy: metrics::joint_id(&plan.strategy, robot_part),
                    strategy_changed: changed,
                    success,
                    reward: res.reward(),
                    final_reward: res.final_reward,
                    duration: res.duration,
                    failure: res.failure.map_or("", |f| f.name()),
                    events: res.events.joined(),
                });
            }
            if output.episode_metrics {
                out.episode_metrics.push(EpisodeMetricRow {
                    participant: p,
                    personality: name.clone(),
                    episode: e,
                    entropy: sm.entropy,
                    qgap: sm.qgap,
                    convergence: paired.then_some(sm.convergence),
                    action_consistency: paired.then_some(sm.action_consistency),
                });
            }
            if output.qtables == QTableSnapshots::EveryEpisode
                || (output.qtables == QTableSnapshots::Final && e + 1 == episodes)
            {
                push_qtable(&mut out.qtables, p, name, e, robot.q(), output.qtable_entries);
            }
            person.adapt(&res, &study.population, &mut rng);
        }
        if m.robot.q_table == QTableLifetime::PerParticipant {
            carried = Some(robot.q().clone());
        }

        // Questionnaires after the run.
        answer_fluency(
            &study.fluency,
            &study.improvement_items,
            &m.fluency,
            &exp,
            person.traits.attitude,
            &person.traits.style,
            rs.item_noise,
            &mut rng,
            &mut answers,
        );
        let fluency_score = study.fluency.composite_score(&answers);
        if output.items {
            push_answers(&mut out, p, name, &study.fluency, &answers);
            if let Some(c) = &study.fluency.composite {
                push_score(&mut out, p, name, &study.fluency.name, c, fluency_score);
            }
            for (cat, idx) in &study.fluency.categories {
                let v = study.fluency.mean_scored(&answers, idx.iter().copied());
                push_score(&mut out, p, name, &study.fluency.name, cat, v);
            }
        }
        answer_perception(
            &study.perception,
            &m.perception,
            params,
            &study.robots[study.reference],
            &exp,
            m.population.perception.noise,
            &person.traits.style,
            rs.item_noise,
            &mut rng,
            &mut answers,
        );
        let score = |i: usize| {
            answers.get(i).map_or(0.0, |&v| study.perception.scale.score(v, study.perception.reverse[i]) as f64)
        };
        let patient_impatient_score = score(study.patient_impatient_item);
        let leader_follower_score = score(study.leader_follower_item);
        if output.items {
            push_answers(&mut out, p, name, &study.perception, &answers);
            for i in 0..study.perception.items.len() {
                let id = study.perception.items[i].clone();
                push_score(&mut out, p, name, &study.perception.name, &id, score(i));
            }
        }

        let changes = metrics::strategy_changes(&keys);
        out.runs.push(RunRow {
            participant: p,
            order,
            personality: name.clone(),
            performance_rate: metrics::performance_rate(exp.successes, episodes, m.metrics.performance_scale),
            cumulative_reward: cumulative,
            total_strategy_changes: changes,
            stability: metrics::stability(changes, episodes),
            fluency_score,
            patient_impatient_score,
            leader_follower_score,
            avg_entropy: policy_metrics::mean(ep_metrics[0].iter().copied()),
            avg_qgap: policy_metrics::mean(ep_metrics[1].iter().copied()),
            avg_convergence: policy_metrics::mean(ep_metrics[2].iter().copied()),
            avg_action_consistency: policy_metrics::mean(ep_metrics[3].iter().copied()),
        });
    }
    out
}

fn push_answers(out: &mut ParticipantOutput, p: usize, personality: &str, q: &ResolvedQuestionnaire, answers: &[i64]) {
    for (item, &value) in q.items.iter().zip(answers) {
        out.items.push(ItemRow {
            participant: p,
            personality: personality.to_string(),
            questionnaire: q.name.clone(),
            item: item.clone(),
            value,
        });
    }
}

fn push_score(out: &mut ParticipantOutput, p: usize, personality: &str, questionnaire: &str, score: &str, value: f64) {
    out.scores.push(ScoreRow {
        participant: p,
        personality: personality.to_string(),
        questionnaire: questionnaire.to_string(),
        score: score.to_string(),
        value,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cells of `rows`: rows × the fields of a row.
    fn cells<T: serde::Serialize>(rows: &[T]) -> u64 {
        let Some(first) = rows.first() else { return 0 };
        let fields = serde_json::to_value(first).ok().and_then(|v| v.as_object().map(|o| o.len())).unwrap_or(0);
        rows.len() as u64 * fields as u64
    }

    #[test]
    fn the_footprint_counts_the_cells_a_participant_writes() {
        let file = crate::models::handover::shipped::handover().expect("shipped study parses");
        let mut s = HandoverStudy::from_file(&file).expect("resolves");
        for qtables in [QTableSnapshots::Final, QTableSnapshots::EveryEpisode, QTableSnapshots::None] {
            for entries in [QTableEntries::Valid, QTableEntries::All] {
                s.set_output(OutputConfig { qtables, qtable_entries: entries, ..OutputConfig::default() });
                let out = simulate_participant(&s, 1, 0);
                let exact = cells(std::slice::from_ref(out.participant.as_ref().unwrap()))
                    + cells(&out.runs)
                    + cells(&out.episodes)
                    + cells(&out.episode_metrics)
                    + cells(&out.qtables);
                let f = s.footprint();
                let estimate = f.fixed_cells + f.cells_per_episode * f.episodes;
                // items and scores are estimated from above (as many scores as items)
                let answers = cells(&out.items) + cells(&out.scores);
                assert!(estimate >= exact + answers, "{qtables:?} {entries:?}: {estimate} < {}", exact + answers);
                assert!(estimate <= exact + 2 * answers, "{qtables:?} {entries:?}: {estimate} too far above");
            }
        }
    }

    #[test]
    fn shipped_study_resolves() {
        let file = crate::models::handover::shipped::handover().expect("shipped study parses");
        let s = HandoverStudy::from_file(&file).expect("resolves");
        assert_eq!(s.personalities[0], "baseline");
        assert_eq!(s.sequences.len(), 4);
        assert!(s.sequences.iter().all(|q| q.len() == 5 && q[0] == 0));
    }
}
