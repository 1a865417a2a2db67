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

use rand::Rng;

use super::config::{Credit, Integration, Pace, Silence};
use super::learner::{Choice, QTable};
use super::workspace::{with_workspace, Marks, QWork, Workspace};
use super::teacher::{appraise, Appraisal, Style, Traits};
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
struct Teacher<'a> {
    goals_seen: f64,
    motivation: f64,
    bias: f64,
    /// The last time motivation and bias were brought up to date.
    clock: f64,
    /// Punished pairs of the current episode.
    marks: &'a mut Marks,
    /// The competence terms (good, other) of the habituation, for `competence_for` goals seen.
    competence: [f64; 2],
    competence_for: f64,
}

impl Teacher<'_> {
    fn gain(&mut self, g: f64) {
        self.motivation = (self.motivation + g).min(1.0);
    }

    /// The habituation factor of [`super::teacher::Population::habituation`],
    /// with the competence terms kept until the goals seen change.
    fn habituation(&mut self, pop: &super::teacher::Population, class: Appraisal, t: f64) -> f64 {
        if self.competence_for.to_bits() != self.goals_seen.to_bits() {
            self.competence =
                [pop.competence(Appraisal::Good, self.goals_seen), pop.competence(Appraisal::Bad, self.goals_seen)];
            self.competence_for = self.goals_seen;
        }
        self.competence[usize::from(class != Appraisal::Good)] * pop.fatigue(t)
    }
}

/// Rewards sent and not yet arrived, by arrival time (ties in sending order).
struct Pending {
    queue: Vec<usize>,
}

impl Pending {
    fn push(&mut self, rewards: &mut Vec<RewardEvent>, event: RewardEvent) {
        let i = rewards.len();
        rewards.push(event);
        let at = self.queue.partition_point(|&j| rewards[j].arrived <= event.arrived);
        self.queue.insert(at, i);
    }

    /// The first reward arriving before `bound` (or at it, with `inclusive`).
    fn pop_before(&mut self, rewards: &[RewardEvent], bound: f64, inclusive: bool) -> Option<usize> {
        let &first = self.queue.first()?;
        let a = rewards[first].arrived;
        if a < bound || (inclusive && a <= bound) {
            Some(self.queue.remove(0))
        } else {
            None
        }
    }
}

/// Runs one session of a teacher with `traits` in a condition with or
/// without gaze and undo, drawing from `rng` (the teacher's stream 0), in
/// this thread's [`Workspace`].
pub fn run_session<R: Rng>(study: &KitchenStudy, traits: &Traits, gaze: bool, undo: bool, rng: &mut R) -> SessionResult {
    with_workspace(study.world.pairs.len(), study.model.agent.q_init, |ws| run_in(study, traits, gaze, undo, rng, ws))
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
    let anticipation = if gaze { traits.anticipation } else { 0.0 };
    let gaze_credit = gaze && agent.credit == Credit::GazeAware;
    let end_limit = timing.session_s;

    let Workspace { q, marks } = ws;
    let capacity = (end_limit / timing.step_s) as usize + 1;
    let mut steps: Vec<StepRecord> = Vec::with_capacity(capacity);
    // at most one reward per announcement, and about one announcement per
    // step: sized once instead of grown by copying
    let mut rewards: Vec<RewardEvent> = Vec::with_capacity(capacity);
    let mut slot_step: Vec<u32> = Vec::with_capacity(capacity);
    let mut pending = Pending { queue: Vec::new() };
    let mut teacher = Teacher {
        goals_seen: 0.0,
        motivation: 1.0,
        bias: pop.config.positivity,
        clock: 0.0,
        marks,
        competence: [0.0; 2],
        competence_for: f64::NAN,
    };
    let mut visits: Vec<u32> = if timing.pace == Pace::Adaptive { vec![0; world.n_states()] } else { Vec::new() };
    let (mut vetoes, mut asks, mut quit) = (0u32, 0u32, false);
    let mut last_arrival = 0.0f64;
    let mut first_goal = false;
    let mut episode = 0u32;
    let mut seen = (1u8 << world.states[0].bowl, 1u8 << world.states[0].tray);
    let mut s = 0u32;
    let mut t = 0.0f64;
    let mut end = end_limit;

    // The announcement's answer: drawn at its onset.
    let announce = |teacher: &mut Teacher,
                    rng: &mut R,
                    rewards: &mut Vec<RewardEvent>,
                    pending: &mut Pending,
                    slot_step: &mut Vec<u32>,
                    s: u32,
                    pair: usize,
                    kind: StepKind,
                    onset: f64,
                    step: u32,
                    seen: (u8, u8)| {
        let slot = slot_step.len() as u32;
        slot_step.push(step);
        let p = world.pairs[pair];
        let truth = appraise(world, s, &p);
        let class = pop.judge(truth, rng);
        let marked = teacher.marks.get(pair);
        let advance = match p.outcome {
            Outcome::Goal => true,
            Outcome::Disaster => false,
            Outcome::Step => {
                let n = world.states[p.next as usize];
                seen.0 & (1 << n.bowl) == 0 || seen.1 & (1 << n.tray) == 0
            }
        };
        let prob = if marked {
            rep.answer
        } else {
            let hab = teacher.habituation(pop, class, onset);
            match traits.style {
                Style::Action => {
                    traits.p0 * hab * if class == Appraisal::Useless { pop.config.useless_rate } else { 1.0 }
                }
                Style::GoalCoach => hab * if advance { 0.9 } else { 0.1 },
            }
        };
        let scale = if marked { rep.scale } else { 1.0 };
        let mut planned = None;
        if bernoulli(rng, prob) {
            if bernoulli(rng, anticipation) {
                let value = pop.value(class, scale, teacher.bias, reward.human_range, rng);
                let latency = pop.latency(traits.latency_median, rng);
                if value < 0.0 {
                    teacher.marks.mark(pair);
                }
                pending.push(
                    rewards,
                    RewardEvent {
                        decided: onset,
                        arrived: onset + latency,
                        value,
                        anticipatory: true,
                        appraisal: class,
                        about: target(world, s, pair),
                        meant_slot: slot,
                        credited_slot: None,
                    },
                );
            } else {
                planned = Some(Planned { class, scale });
            }
        }
        Announcement { slot, pair, kind, onset, planned }
    };

    // Credits reward `i` (arrived) to the last executed step.
    let credit_latest = |steps: &mut Vec<StepRecord>, rewards: &mut [RewardEvent], i: usize| {
        if let Some(last) = steps.last_mut() {
            last.human_sum += rewards[i].value;
            last.human_n += 1;
            rewards[i].credited_slot = Some(last.slot);
        }
    };

    // The Q-update of the last executed step (its credit window has closed).
    let close = |q: &mut QWork, steps: &[StepRecord], first_goal_before: bool| {
        let Some(st) = steps.last() else { return };
        let p = world.pairs[st.pair as usize];
        let terminal = p.outcome.terminal();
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
        q.update(world, st.pair as usize, r, (!terminal).then_some(p.next), alpha, agent.gamma);
    };
    // first goal as of the last step's execution (for `silence = "good"`)
    let mut first_goal_at_last = false;

    'session: loop {
        // The decision at t: motivation, drift, quitting.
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
                teacher.bias += normal(rng, 0.0, pop.config.drift_per_minute * (dt / 60.0).sqrt());
            }
            teacher.clock = t;
        }
        if t >= end_limit {
            break;
        }
        while let Some(i) = pending.pop_before(&rewards, t, true) {
            last_arrival = rewards[i].arrived;
            credit_latest(&mut steps, &mut rewards, i);
        }
        if agent.ask_after_s > 0.0 && t - last_arrival >= agent.ask_after_s {
            asks += 1;
            teacher.goals_seen /= 2.0;
            last_arrival = t;
        }
        let step_no = steps.len() as u32;
        // Undo, or an ε-greedy choice.
        let undo_pair = if undo {
            steps.last().and_then(|last| {
                let p = world.pairs[last.pair as usize];
                if last.human_n == 0 || last.human_sum >= 0.0 || p.outcome.terminal() {
                    return None;
                }
                p.action.inverse().and_then(|inv| world.find(s, inv))
            })
        } else {
            None
        };
        let (pair, kind) = match undo_pair {
            Some(p) => (p, StepKind::Undo),
            None => match q.table.choose(world, s, agent.epsilon, &[], rng) {
                Some((p, Choice::Policy)) => (p, StepKind::Policy),
                Some((p, Choice::Explore)) => (p, StepKind::Explore),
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
        let mut ann =
            announce(&mut teacher, rng, &mut rewards, &mut pending, &mut slot_step, s, pair, kind, t, step_no, seen);
        let mut excluded: Vec<usize> = Vec::new();
        let (mut ann_sum, mut ann_n) = (0.0f64, 0u32);
        // The gaze (or pause).
        loop {
            let exec = ann.onset + timing.gaze_s;
            let bound = exec.min(end_limit);
            let Some(i) = pending.pop_before(&rewards, bound, false) else { break };
            let r = rewards[i];
            last_arrival = r.arrived;
            if !gaze_credit {
                credit_latest(&mut steps, &mut rewards, i);
                continue;
            }
            rewards[i].credited_slot = Some(ann.slot);
            ann_sum += r.value;
            ann_n += 1;
            let remaining = world.range(s).len() - excluded.len();
            if agent.veto && r.value < 0.0 && remaining > 1 {
                let target_r = ann_sum.clamp(reward.human_range[0], reward.human_range[1]);
                q.move_toward(ann.pair, target_r, agent.alpha);
                vetoes += 1;
                excluded.push(ann.pair);
                ann_sum = 0.0;
                ann_n = 0;
                let Some((p, _)) = q.table.choose(world, s, agent.epsilon, &excluded, rng) else { break 'session };
                ann = announce(
                    &mut teacher,
                    rng,
                    &mut rewards,
                    &mut pending,
                    &mut slot_step,
                    s,
                    p,
                    StepKind::VetoRechoice,
                    r.arrived,
                    step_no,
                    seen,
                );
            }
        }
        let exec = ann.onset + timing.gaze_s;
        if exec >= end_limit {
            break;
        }
        // The execution: the window of the previous step closes.
        close(q, &steps, first_goal_at_last);
        let pair = world.pairs[ann.pair];
        if teacher.marks.get(ann.pair) {
            teacher.gain(rep.motivation);
        }
        let env_reward = match pair.outcome {
            Outcome::Step => reward.step,
            Outcome::Goal => reward.goal,
            Outcome::Disaster => reward.disaster,
        };
        first_goal_at_last = first_goal;
        steps.push(StepRecord {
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
            let value = pop.value(plan.class, plan.scale, teacher.bias, reward.human_range, rng);
            let latency = pop.latency(traits.latency_median, rng);
            if value < 0.0 {
                teacher.marks.mark(ann.pair);
            }
            pending.push(
                &mut rewards,
                RewardEvent {
                    decided: exec,
                    arrived: exec + latency,
                    value,
                    anticipatory: false,
                    appraisal: plan.class,
                    about: target(world, s, ann.pair),
                    meant_slot: ann.slot,
                    credited_slot: None,
                },
            );
        }
        match pair.outcome {
            Outcome::Step => {
                let n = world.states[pair.next as usize];
                let new = seen.0 & (1 << n.bowl) == 0 || seen.1 & (1 << n.tray) == 0;
                seen = (seen.0 | 1 << n.bowl, seen.1 | 1 << n.tray);
                if new {
                    teacher.gain(pop.config.motivation.advance);
                }
            }
            outcome => {
                if outcome == Outcome::Goal {
                    first_goal = true;
                    teacher.goals_seen += 1.0;
                    teacher.gain(pop.config.motivation.goal);
                }
                episode += 1;
                teacher.marks.clear();
                seen = (1u8 << world.states[0].bowl, 1u8 << world.states[0].tray);
            }
        }
        s = pair.next;
        t = ann.onset + duration;
    }
    // The end: rewards arriving by then go to the last step, later ones to none.
    while let Some(i) = pending.pop_before(&rewards, end, true) {
        credit_latest(&mut steps, &mut rewards, i);
    }
    close(q, &steps, first_goal_at_last);
    let greedy = q.table.greedy_length(world, 2 * world.shortest_from_start() as usize);
    let q = (m.output.qtables == super::config::QTables::Final).then(|| q.table.clone());
    SessionResult { steps, rewards, slot_step, greedy, q, vetoes, asks, quit, seconds: end }
}
