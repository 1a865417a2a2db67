//! A session's rows and its metrics (section 4 of the study's spec):
//!
//! - `actions_to_first_goal`: actions up to and including the first goal,
//!   `actions + 1` when there is none (censored; the `first_goal_reached`
//!   flag says which);
//! - `learned`: the final greedy policy (ties: the first legal action)
//!   reaches the goal from S0 within 2 × d(S0) actions; `greedy_length` its
//!   length, else 2 × d(S0) + 1;
//! - `feedback_rate` = rewards sent / actions; `habituation` = the rewards
//!   per action about the last third of the actions minus those about the
//!   first third (⌊actions / 3⌋ each; 0 under 3 actions);
//! - `mean_reward`, `positive_share`, `anticipatory_share`,
//!   `misattributed_share` over the rewards sent (0 without any); a reward is
//!   misattributed when credited to another announcement than the one the
//!   teacher judged, or to none (before the first action, after the end).

use super::config::QTables;
use super::rows::{EpisodeRow, KitchenOutput, Level, ParticipantRow, QRow, RewardRow, SessionRow, StepRow};
use super::session::{target, SessionResult, StepKind};
use super::teacher::Traits;
use super::world::{State, OBJECTS, PLACES};
use super::KitchenStudy;

/// `on` / `off`.
fn on(b: bool) -> &'static str {
    if b {
        "on"
    } else {
        "off"
    }
}

/// The name of a target code of [`target`].
pub fn target_name(code: u8) -> &'static str {
    if code < 3 {
        PLACES[code as usize]
    } else {
        OBJECTS[(code - 3) as usize]
    }
}

/// `x / n`, 0 for n = 0.
fn share(x: usize, n: usize) -> f64 {
    if n == 0 {
        0.0
    } else {
        x as f64 / n as f64
    }
}

/// What a session's steps count: the index of the first goal, the goals,
/// the disasters and the undos.
struct StepCounts {
    first_goal: Option<usize>,
    goals: usize,
    disasters: usize,
    undos: usize,
}

/// The [`StepCounts`] of session `r`, in one pass over its steps.
fn step_counts(study: &KitchenStudy, r: &SessionResult) -> StepCounts {
    use super::world::Outcome;
    let mut c = StepCounts { first_goal: None, goals: 0, disasters: 0, undos: 0 };
    for (i, s) in r.steps.iter().enumerate() {
        match study.world.pairs[s.pair as usize].outcome {
            Outcome::Goal => {
                c.first_goal.get_or_insert(i);
                c.goals += 1;
            }
            Outcome::Disaster => c.disasters += 1,
            Outcome::Step => {}
        }
        c.undos += usize::from(s.kind == StepKind::Undo);
    }
    c
}

/// What a session's rewards count: the sum of their values (in sending
/// order), the positive, anticipatory and misattributed ones, and those
/// meant for a step of the first and of the last third of the steps
/// (⌊actions / 3⌋ each).
struct RewardCounts {
    sum: f64,
    positive: usize,
    anticipatory: usize,
    misattributed: usize,
    first_third: usize,
    last_third: usize,
}

/// The [`RewardCounts`] of session `r`, in one pass over its rewards.
fn reward_counts(r: &SessionResult) -> RewardCounts {
    let n = r.steps.len();
    let third = n / 3;
    let mut c = RewardCounts { sum: 0.0, positive: 0, anticipatory: 0, misattributed: 0, first_third: 0, last_third: 0 };
    for e in &r.rewards {
        c.sum += e.value;
        c.positive += usize::from(e.value > 0.0);
        c.anticipatory += usize::from(e.anticipatory);
        c.misattributed += usize::from(e.credited_slot != Some(e.meant_slot));
        let meant = r.slot_step[e.meant_slot as usize] as usize;
        c.first_third += usize::from(meant < third);
        c.last_third += usize::from(meant >= n - third);
    }
    c
}

/// Teacher `p`'s rows of every table the output settings ask for.
pub fn rows(
    study: &KitchenStudy,
    p: usize,
    level: &str,
    gaze: bool,
    undo: bool,
    traits: &Traits,
    r: &SessionResult,
) -> KitchenOutput {
    let world = &study.world;
    let o = &study.model.output;
    let (g, u) = (on(gaze), on(undo));
    let n = r.steps.len();
    let steps = step_counts(study, r);
    let (first_goal, goals, disasters) = (steps.first_goal, steps.goals, steps.disasters);
    let open = r.steps.last().is_some_and(|s| !world.pairs[s.pair as usize].outcome.terminal());
    let limit = 2 * world.shortest_from_start() as usize;
    let greedy = r.greedy;
    let sent = r.rewards.len();
    let misattributed = |e: &super::session::RewardEvent| e.credited_slot != Some(e.meant_slot);
    let counts = reward_counts(r);
    let third = n / 3;
    let habituation =
        if third == 0 { 0.0 } else { (counts.last_third as f64 - counts.first_third as f64) / third as f64 };
    let mean_reward = if sent == 0 { 0.0 } else { counts.sum / sent as f64 };
    let session = SessionRow {
        participant: p,
        condition: level.to_string(),
        gaze: g,
        undo: u,
        block: p / study.model.allocation.block_size.max(1),
        actions: n,
        episodes: goals + disasters + usize::from(open),
        goals,
        disasters,
        first_goal_reached: u8::from(first_goal.is_some()),
        actions_to_first_goal: first_goal.map_or(n + 1, |i| i + 1),
        learned: u8::from(greedy.is_some()),
        greedy_length: greedy.unwrap_or(limit + 1),
        rewards_given: sent,
        feedback_rate: share(sent, n),
        habituation,
        mean_reward,
        positive_share: share(counts.positive, sent),
        anticipatory_share: share(counts.anticipatory, sent),
        misattributed_share: share(counts.misattributed, sent),
        undos: steps.undos,
        vetoes: r.vetoes,
        asks: r.asks,
        quit: u8::from(r.quit),
        session_seconds: r.seconds,
    };
    let mut out = KitchenOutput {
        sessions: vec![session],
        participants: vec![ParticipantRow {
            participant: p,
            condition: level.to_string(),
            gaze: g,
            undo: u,
            answer_p0: traits.p0,
            latency_median: traits.latency_median,
            anticipation: if gaze { traits.anticipation } else { 0.0 },
            patience: traits.patience,
            style: traits.style.name(),
            drift_sd: study.model.population.drift_per_minute,
        }],
        ..KitchenOutput::default()
    };
    let shared = Level(level.into());
    if o.episodes {
        let mut start = 0usize;
        while start < n {
            let ep = r.steps[start].episode;
            let end = r.steps[start..].iter().position(|s| s.episode != ep).map_or(n, |k| start + k);
            let slice = &r.steps[start..end];
            let last = world.pairs[slice[slice.len() - 1].pair as usize].outcome;
            out.episodes.push(EpisodeRow {
                participant: p,
                condition: shared.clone(),
                gaze: g,
                undo: u,
                episode: ep,
                first_step: start,
                last_step: end - 1,
                actions: end - start,
                outcome: if last.terminal() { last.name() } else { "open" },
                human_rewards: slice.iter().map(|s| s.human_n).sum(),
                env_return: slice.iter().map(|s| s.env_reward).sum(),
                human_return: slice.iter().map(|s| s.human_sum).sum(),
            });
            start = end;
        }
    }
    if o.rewards {
        out.rewards = r
            .rewards
            .iter()
            .enumerate()
            .map(|(i, e)| RewardRow {
                participant: p,
                condition: shared.clone(),
                gaze: g,
                undo: u,
                reward: i,
                t_decided: e.decided,
                t_arrived: e.arrived,
                value: e.value,
                kind: if e.anticipatory { "anticipatory" } else { "feedback" },
                appraisal: e.appraisal.name(),
                about: target_name(e.about),
                meant_step: r.slot_step[e.meant_slot as usize],
                credited_step: e.credited_slot.map(|c| r.slot_step[c as usize]),
                misattributed: u8::from(misattributed(e)),
            })
            .collect();
    }
    if o.steps {
        let name = |s: &State| s.to_string();
        out.steps = r
            .steps
            .iter()
            .enumerate()
            .map(|(k, st)| {
                let pair = world.pairs[st.pair as usize];
                let before = world.states[st.state as usize];
                let entered = super::world::transition(&world.options, &before, pair.action).state;
                StepRow {
                    participant: p,
                    condition: shared.clone(),
                    gaze: g,
                    undo: u,
                    step: k,
                    t: st.t,
                    episode: st.episode,
                    state: name(&before),
                    action: pair.action.to_string(),
                    gaze_target: if gaze { target_name(target(world, st.state, st.pair as usize)) } else { "" },
                    kind: st.kind.name(),
                    next_state: name(&entered),
                    env_reward: st.env_reward,
                    outcome: pair.outcome.name(),
                    distance_to_goal: world.distance[st.state as usize],
                }
            })
            .collect();
    }
    if let (QTables::Final, Some(q)) = (o.qtables, &r.q) {
        let q0 = study.model.agent.q_init;
        for s in 0..world.n_states() as u32 {
            for pi in world.range(s) {
                if q.q[pi] != q0 {
                    out.qtables.push(QRow {
                        participant: p,
                        state: world.states[s as usize].to_string(),
                        action: world.pairs[pi].action.to_string(),
                        q: q.q[pi],
                    });
                }
            }
        }
    }
    out
}
