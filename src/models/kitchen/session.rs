//! One teaching session on a real-time clock (sections 2 and 3 of the
//! study's spec).
//!
//! The time line of step k: at its start t_k the agent decides (ε-greedy, or
//! the undo of the last step); during [t_k, t_k + gaze_s) it gazes at the
//! target of the chosen action (gaze conditions) or pauses (the others);
//! at e_k = t_k + gaze_s the action executes; the next step starts at
//! t_k + step_s. The teacher judges each action and, if they answer, sends
//! one reward: on seeing the gaze (anticipatory, from t_k) or the action
//! (feedback, from e_k), arriving one latency later. A reward is credited by
//! its arrival time τ alone: under `credit = "latest"` to the last action
//! whose execution had begun by τ; under `"gaze_aware"` a reward arriving
//! during a gaze goes to the announced action (and with `veto`, a negative
//! one cancels it: Q(s, a) += α (r − Q(s, a)), then a new choice among the
//! other actions with a new gaze). A step's Q-update is made once its credit
//! window has closed, at the execution of the next action (or the session's
//! end), with
//!
//! - `integration = "replace"`: clamp(Σ r_h, range) if any human reward was
//!   credited to the step, else the environment's reward (a terminal step:
//!   its ±1 plus Σ r_h);
//! - `integration = "sum"`: r_env + Σ r_h.
//!
//! Undo (the undo conditions): if at a decision the rewards credited so far
//! to the last executed step sum to < 0, the step was not terminal and its
//! inverse is legal now, the next action is that inverse.
//!
//! The teacher's motivation M starts at 1, falls by 1/patience per second,
//! rises by `advance` at a new Bowl or Tray state in the episode and by
//! `goal` at a goal (capped at 1), falls by `repeat_after_negative.motivation`
//! when a punished (s, a) is repeated in the episode; at M = 0 they quit.

use std::collections::VecDeque;

use rand::Rng;

use super::config::{AgentConfig, Credit, Integration, Pace, RewardConfig, Silence};
use super::facts::{Fact, NO_PAIR};
use super::learner::{Choice, QTable};
use super::teacher::{Appraisal, Population, Style, Traits};
use super::workspace::{with_workspace, FatigueTable, Marks, QWork, Workspace, WorkspaceFor};
use super::world::{Action, Outcome, World};
use super::KitchenStudy;
use crate::sim::random::{bernoulli, normal};

/// How a step's action was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// Greedy.
    Policy,
    /// ε-exploration.
    Explore,
    /// The inverse of a punished step.
    Undo,
    /// A new choice after a veto.
    VetoRechoice,
}

impl StepKind {
    /// `policy`, `explore`, `undo`, `veto_rechoice`.
    pub fn name(self) -> &'static str {
        match self {
            StepKind::Policy => "policy",
            StepKind::Explore => "explore",
            StepKind::Undo => "undo",
            StepKind::VetoRechoice => "veto_rechoice",
        }
    }
}

/// One executed action.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// The announcement (slot) that executed.
    pub slot: u32,
    /// Start of its (last) gaze or pause (s).
    pub t: f64,
    /// Execution time (s).
    pub exec: f64,
    /// The state it was taken in.
    pub state: u32,
    /// Its pair index.
    pub pair: u32,
    /// How it was chosen.
    pub kind: StepKind,
    /// Episode (0-based).
    pub episode: u32,
    /// The environment's reward.
    pub env_reward: f64,
    /// Σ of the human rewards credited to it.
    pub human_sum: f64,
    /// How many were credited.
    pub human_n: u32,
}

/// One human reward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RewardEvent {
    /// When the teacher decided (gaze onset or execution).
    pub decided: f64,
    /// When it arrived.
    pub arrived: f64,
    /// Its value.
    pub value: f64,
    /// Sent on the gaze.
    pub anticipatory: bool,
    /// The teacher's judgement.
    pub appraisal: Appraisal,
    /// What the judged action acts on (0–2 a place, 3–7 an object).
    pub about: u8,
    /// The announcement it was about.
    pub meant_slot: u32,
    /// The announcement it was credited to (none: before the first action or after the session).
    pub credited_slot: Option<u32>,
}

/// Everything one session produces.
#[derive(Debug, Clone)]
pub struct SessionResult {
    /// The executed actions.
    pub steps: Vec<StepRecord>,
    /// Every human reward sent, in sending order.
    pub rewards: Vec<RewardEvent>,
    /// The step number of each announcement (vetoed ones share their step's).
    pub slot_step: Vec<u32>,
    /// The length of the final greedy policy's path to the goal (ties: the
    /// first legal action), if it reaches it within 2 × d(S0) actions.
    pub greedy: Option<usize>,
    /// The final Q-table (only when the output asks for it).
    pub q: Option<QTable>,
    /// Announcements vetoed.
    pub vetoes: u32,
    /// Requests for encouragement.
    pub asks: u32,
    /// The teacher quit.
    pub quit: bool,
    /// The session's length (s).
    pub seconds: f64,
}

/// What a pair acts on: the place the agent will face (GO), the object
/// (PICK-UP), the surface faced (PUT-DOWN), the target (USE).
pub fn target(world: &World, s: u32, p: usize) -> u8 {
    let pair = world.pairs[p];
    match pair.action {
        Action::Left | Action::Right => world.states[pair.next as usize].agent,
        Action::PickUp(o) | Action::Use(_, o) => 3 + o,
        Action::PutDown(_) => world.states[s as usize].agent,
    }
}

/// A feedback answer drawn at the announcement, sent at the execution.
#[derive(Debug, Clone, Copy)]
struct Planned {
    class: Appraisal,
    scale: f64,
}

/// The current announcement: its slot, pair, gaze onset and what the
/// teacher plans to send on its execution.
#[derive(Debug, Clone, Copy)]
struct Announcement {
    slot: u32,
    pair: usize,
    kind: StepKind,
    onset: f64,
    planned: Option<Planned>,
}

/// The teacher's running state.
struct Teacher {
    goals_seen: f64,
    motivation: f64,
    bias: f64,
    /// The last time motivation and bias were brought up to date.
    clock: f64,
    /// The competence terms (good, other) of the habituation, for `competence_for` goals seen.
    competence: [f64; 2],
    competence_for: f64,
}

impl Teacher {
    fn gain(&mut self, g: f64) {
        self.motivation = (self.motivation + g).min(1.0);
    }

    /// The habituation factor of [`super::teacher::Population::habituation`]
    /// with the attention term `fatigue` at the onset, the competence terms
    /// kept until the goals seen change.
    fn habituation(&mut self, pop: &Population, class: Appraisal, fatigue: f64) -> f64 {
        if self.competence_for.to_bits() != self.goals_seen.to_bits() {
            self.competence =
                [pop.competence(Appraisal::Good, self.goals_seen), pop.competence(Appraisal::Bad, self.goals_seen)];
            self.competence_for = self.goals_seen;
        }
        self.competence[usize::from(class != Appraisal::Good)] * fatigue
    }
}

/// Rewards sent and not yet arrived, by arrival time (ties in sending
/// order): (arrival time, index in the session's rewards). A reward almost
/// always arrives after those already in flight, so it is appended; an
/// earlier one is inserted at its place.
struct Pending {
    queue: VecDeque<(f64, u32)>,
}

impl Pending {
    fn push(&mut self, arrived: f64, i: usize) {
        match self.queue.back() {
            Some(&(last, _)) if last > arrived => {
                let at = self.queue.partition_point(|&(a, _)| a <= arrived);
                self.queue.insert(at, (arrived, i as u32));
            }
            _ => self.queue.push_back((arrived, i as u32)),
        }
    }

    /// The first reward arriving before `bound` (or at it, with `inclusive`).
    fn pop_before(&mut self, bound: f64, inclusive: bool) -> Option<usize> {
        let &(a, i) = self.queue.front()?;
        if a < bound || (inclusive && a <= bound) {
            self.queue.pop_front();
            Some(i as usize)
        } else {
            None
        }
    }
}

/// A session in progress: what it reads (the study, the pairs' [`Fact`]s,
/// the teacher's traits), the stream it draws from, the thread's buffers and
/// the records it writes.
struct Run<'a, R> {
    facts: &'a [Fact],
    pop: &'a Population,
    traits: &'a Traits,
    agent: &'a AgentConfig,
    reward: &'a RewardConfig,
    /// The teacher's share of answers on the gaze (0 without gaze).
    anticipation: f64,
    rng: &'a mut R,
    q: &'a mut QWork,
    /// Punished pairs of the current episode.
    marks: &'a mut Marks,
    fatigue: &'a mut FatigueTable,
    teacher: Teacher,
    steps: Vec<StepRecord>,
    rewards: Vec<RewardEvent>,
    slot_step: Vec<u32>,
    pending: Pending,
    /// max_a Q(s, a) of the state the current action was chosen in, as the
    /// greedy choice found it, while no Q-value of that state has changed
    /// since (the maximum of the Q-target of the step that entered it).
    known_max: Option<(u32, f64)>,
}

impl<R: Rng> Run<'_, R> {
    /// The announcement of `pair` (step `step`, gaze onset `onset`, the Bowl
    /// and Tray states `seen` in the episode) and the teacher's answer to it,
    /// drawn at its onset: the judgement, whether they answer, and whether
    /// on the gaze (then the reward is sent now) or on the execution.
    #[inline(always)]
    fn announce(&mut self, pair: usize, kind: StepKind, onset: f64, step: u32, seen: (u8, u8)) -> Announcement {
        let slot = self.slot_step.len() as u32;
        self.slot_step.push(step);
        let fact = self.facts[pair];
        let pop = self.pop;
        let rep = pop.config.repeat_after_negative;
        let class = pop.judge(fact.truth, &mut *self.rng);
        let marked = self.marks.get(pair);
        let prob = if marked {
            rep.answer
        } else {
            let fatigue = self.fatigue.at(onset, |t| pop.fatigue(t));
            let hab = self.teacher.habituation(pop, class, fatigue);
            match self.traits.style {
                Style::Action => {
                    self.traits.p0 * hab * if class == Appraisal::Useless { pop.config.useless_rate } else { 1.0 }
                }
                Style::GoalCoach => hab * if advances(&fact, seen) { 0.9 } else { 0.1 },
            }
        };
        let scale = if marked { rep.scale } else { 1.0 };
        let mut planned = None;
        if bernoulli(&mut *self.rng, prob) {
            if bernoulli(&mut *self.rng, self.anticipation) {
                self.send(pair, class, scale, onset, true, slot);
            } else {
                planned = Some(Planned { class, scale });
            }
        }
        Announcement { slot, pair, kind, onset, planned }
    }

    /// Sends the reward for `pair` judged `class` (magnitude factor `scale`),
    /// decided at `decided` about announcement `slot`: its value, then its
    /// latency; a negative one marks the pair as punished in the episode.
    #[inline(always)]
    fn send(&mut self, pair: usize, class: Appraisal, scale: f64, decided: f64, anticipatory: bool, slot: u32) {
        let value = self.pop.value(class, scale, self.teacher.bias, self.reward.human_range, &mut *self.rng);
        let latency = self.pop.latency(self.traits.latency_median, &mut *self.rng);
        if value < 0.0 {
            self.marks.mark(pair);
        }
        let arrived = decided + latency;
        self.pending.push(arrived, self.rewards.len());
        self.rewards.push(RewardEvent {
            decided,
            arrived,
            value,
            anticipatory,
            appraisal: class,
            about: self.facts[pair].about,
            meant_slot: slot,
            credited_slot: None,
        });
    }

    /// Credits reward `i` (arrived) to the last executed step.
    fn credit_latest(&mut self, i: usize) {
        if let Some(last) = self.steps.last_mut() {
            last.human_sum += self.rewards[i].value;
            last.human_n += 1;
            self.rewards[i].credited_slot = Some(last.slot);
        }
    }

    /// The Q-update of the last executed step (its credit window has closed).
    #[inline(always)]
    fn close(&mut self, first_goal_before: bool) {
        let (agent, reward) = (self.agent, self.reward);
        let Some(st) = self.steps.last() else { return };
        let fact = self.facts[st.pair as usize];
        let terminal = fact.outcome.terminal();
        let env = if !terminal && st.human_n == 0 && agent.silence == Silence::Good && first_goal_before {
            agent.silence_reward
        } else {
            st.env_reward
        };
        let r = match (reward.integration, st.human_n > 0) {
            (Integration::Replace, true) if terminal => env + st.human_sum,
            (Integration::Replace, true) => st.human_sum.clamp(reward.human_range[0], reward.human_range[1]),
            (Integration::Replace, false) => env,
            (Integration::Sum, _) => env + st.human_sum,
        };
        let alpha = if st.human_n > 0 && st.human_sum < 0.0 {
            (agent.alpha * agent.negative_alpha_scale).min(1.0)
        } else {
            agent.alpha
        };
        let pair = st.pair as usize;
        match self.known_max.take() {
            Some((state, max)) if !terminal && state == fact.next => {
                self.q.update_with_max(pair, r, Some(max), alpha, agent.gamma)
            }
            _ => self.q.update_over(pair, r, (!terminal).then(|| fact.next_pairs()), alpha, agent.gamma),
        }
    }

    /// The pair undoing the last executed step (taken in the current
    /// state), if the undo condition holds: rewards credited to it so far
    /// sum to < 0, it was not terminal, its inverse is legal.
    fn undo_pair(&self) -> Option<usize> {
        let last = self.steps.last()?;
        let fact = self.facts[last.pair as usize];
        if last.human_n == 0 || last.human_sum >= 0.0 || fact.outcome.terminal() || fact.undo == NO_PAIR {
            return None;
        }
        Some(fact.undo as usize)
    }
}

/// Whether `fact`'s pair advances the recipe in an episode that has seen
/// the Bowl and Tray states `seen` (a bit per state): a goal, or a step into
/// a Bowl or Tray state not seen yet.
fn advances(fact: &Fact, seen: (u8, u8)) -> bool {
    match fact.outcome {
        Outcome::Goal => true,
        Outcome::Disaster => false,
        Outcome::Step => seen.0 & fact.bowl_bit == 0 || seen.1 & fact.tray_bit == 0,
    }
}

/// Runs one session of a teacher with `traits` in a condition with or
/// without gaze and undo, drawing from `rng` (the teacher's stream 0), in
/// this thread's [`Workspace`].
pub fn run_session<R: Rng>(study: &KitchenStudy, traits: &Traits, gaze: bool, undo: bool, rng: &mut R) -> SessionResult {
    let needs = WorkspaceFor {
        pairs: study.world.pairs.len(),
        q0: study.model.agent.q_init,
        step_s: study.model.timing.step_s,
        attention_s: study.population.config.habituation.attention_s,
    };
    with_workspace(needs, |ws| run_in(study, traits, gaze, undo, rng, ws))
}

fn run_in<R: Rng>(
    study: &KitchenStudy,
    traits: &Traits,
    gaze: bool,
    undo: bool,
    rng: &mut R,
    ws: &mut Workspace,
) -> SessionResult {
    let world = &study.world;
    let m = &study.model;
    let (agent, timing, reward) = (&m.agent, &m.timing, &m.reward);
    let pop = &study.population;
    let rep = pop.config.repeat_after_negative;
    let gaze_credit = gaze && agent.credit == Credit::GazeAware;
    let end_limit = timing.session_s;

    let Workspace { q, marks, fatigue } = ws;
    let capacity = (end_limit / timing.step_s) as usize + 1;
    let mut run = Run {
        facts: &study.facts.pairs,
        pop,
        traits,
        agent,
        reward,
        anticipation: if gaze { traits.anticipation } else { 0.0 },
        rng,
        q,
        marks,
        fatigue,
        teacher: Teacher {
            goals_seen: 0.0,
            motivation: 1.0,
            bias: pop.config.positivity,
            clock: 0.0,
            competence: [0.0; 2],
            competence_for: f64::NAN,
        },
        steps: Vec::with_capacity(capacity),
        // at most one reward per announcement, and about one announcement per
        // step: sized once instead of grown by copying
        rewards: Vec::with_capacity(capacity),
        slot_step: Vec::with_capacity(capacity),
        pending: Pending { queue: VecDeque::with_capacity(8) },
        known_max: None,
    };
    let mut visits: Vec<u32> = if timing.pace == Pace::Adaptive { vec![0; world.n_states()] } else { Vec::new() };
    let (mut vetoes, mut asks, mut quit) = (0u32, 0u32, false);
    let mut last_arrival = 0.0f64;
    let mut first_goal = false;
    let mut episode = 0u32;
    let start_seen = (1u8 << world.states[0].bowl, 1u8 << world.states[0].tray);
    let mut seen = start_seen;
    let mut s = 0u32;
    let mut t = 0.0f64;
    let mut end = end_limit;
    // first goal as of the last step's execution (for `silence = "good"`)
    let mut first_goal_at_last = false;

    'session: loop {
        // The decision at t: motivation, drift, quitting.
        let teacher = &mut run.teacher;
        let dt = t - teacher.clock;
        if dt > 0.0 {
            let before = teacher.motivation;
            teacher.motivation -= dt / traits.patience;
            if pop.config.motivation.quitting && teacher.motivation <= 0.0 {
                end = (teacher.clock + before.max(0.0) * traits.patience).min(end_limit);
                quit = end < end_limit;
                break 'session;
            }
            if pop.config.drift_per_minute > 0.0 {
                teacher.bias += normal(&mut *run.rng, 0.0, pop.config.drift_per_minute * (dt / 60.0).sqrt());
            }
            teacher.clock = t;
        }
        if t >= end_limit {
            break;
        }
        while let Some(i) = run.pending.pop_before(t, true) {
            last_arrival = run.rewards[i].arrived;
            run.credit_latest(i);
        }
        if agent.ask_after_s > 0.0 && t - last_arrival >= agent.ask_after_s {
            asks += 1;
            run.teacher.goals_seen /= 2.0;
            last_arrival = t;
        }
        let step_no = run.steps.len() as u32;
        // Undo, or an ε-greedy choice.
        let undo_pair = if undo { run.undo_pair() } else { None };
        let (pair, kind) = match undo_pair {
            Some(p) => (p, StepKind::Undo),
            None => match run.q.table.choose_with_max(world, s, agent.epsilon, &mut *run.rng) {
                Some((p, choice, max)) => {
                    run.known_max = max.map(|m| (s, m));
                    (p, if choice == Choice::Policy { StepKind::Policy } else { StepKind::Explore })
                }
                None => break,
            },
        };
        let duration = match timing.pace {
            Pace::Fixed => timing.step_s,
            Pace::Adaptive => {
                let v = &mut visits[s as usize];
                *v += 1;
                if *v > timing.known_visits {
                    timing.known_step_s
                } else {
                    timing.unknown_step_s
                }
            }
        };
        let mut ann = run.announce(pair, kind, t, step_no, seen);
        let mut excluded: Vec<usize> = Vec::new();
        let (mut ann_sum, mut ann_n) = (0.0f64, 0u32);
        // The gaze (or pause).
        loop {
            let exec = ann.onset + timing.gaze_s;
            let bound = exec.min(end_limit);
            let Some(i) = run.pending.pop_before(bound, false) else { break };
            let r = run.rewards[i];
            last_arrival = r.arrived;
            if !gaze_credit {
                run.credit_latest(i);
                continue;
            }
            run.rewards[i].credited_slot = Some(ann.slot);
            ann_sum += r.value;
            ann_n += 1;
            let remaining = world.range(s).len() - excluded.len();
            if agent.veto && r.value < 0.0 && remaining > 1 {
                let target_r = ann_sum.clamp(reward.human_range[0], reward.human_range[1]);
                run.q.move_toward(ann.pair, target_r, agent.alpha);
                run.known_max = None;
                vetoes += 1;
                excluded.push(ann.pair);
                ann_sum = 0.0;
                ann_n = 0;
                let Some((p, _)) = run.q.table.choose(world, s, agent.epsilon, &excluded, &mut *run.rng) else {
                    break 'session;
                };
                ann = run.announce(p, StepKind::VetoRechoice, r.arrived, step_no, seen);
            }
        }
        let exec = ann.onset + timing.gaze_s;
        if exec >= end_limit {
            break;
        }
        // The execution: the window of the previous step closes.
        run.close(first_goal_at_last);
        let fact = run.facts[ann.pair];
        if run.marks.get(ann.pair) {
            run.teacher.gain(rep.motivation);
        }
        let env_reward = match fact.outcome {
            Outcome::Step => reward.step,
            Outcome::Goal => reward.goal,
            Outcome::Disaster => reward.disaster,
        };
        first_goal_at_last = first_goal;
        run.steps.push(StepRecord {
            slot: ann.slot,
            t: ann.onset,
            exec,
            state: s,
            pair: ann.pair as u32,
            kind: ann.kind,
            episode,
            env_reward,
            human_sum: ann_sum,
            human_n: ann_n,
        });
        if let Some(plan) = ann.planned {
            run.send(ann.pair, plan.class, plan.scale, exec, false, ann.slot);
        }
        match fact.outcome {
            Outcome::Step => {
                let new = seen.0 & fact.bowl_bit == 0 || seen.1 & fact.tray_bit == 0;
                seen = (seen.0 | fact.bowl_bit, seen.1 | fact.tray_bit);
                if new {
                    run.teacher.gain(pop.config.motivation.advance);
                }
            }
            outcome => {
                if outcome == Outcome::Goal {
                    first_goal = true;
                    run.teacher.goals_seen += 1.0;
                    run.teacher.gain(pop.config.motivation.goal);
                }
                episode += 1;
                run.marks.clear();
                seen = start_seen;
            }
        }
        s = fact.next;
        t = ann.onset + duration;
    }
    // The end: rewards arriving by then go to the last step, later ones to none.
    while let Some(i) = run.pending.pop_before(end, true) {
        run.credit_latest(i);
    }
    run.close(first_goal_at_last);
    let q = &run.q.table;
    let greedy = q.greedy_length(world, 2 * world.shortest_from_start() as usize);
    let q = (m.output.qtables == super::config::QTables::Final).then(|| q.clone());
    let Run { steps, rewards, slot_step, .. } = run;
    SessionResult { steps, rewards, slot_step, greedy, q, vetoes, asks, quit, seconds: end }
}
