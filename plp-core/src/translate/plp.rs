//! The automaton of one PLP (semantics in the [module docs](super)).

use std::borrow::Cow;

use crate::hash::HashSet;

use super::emit::{AutomatonBuilder, EdgeSpec, all, and, any, not};
use super::lower::Kind;
use super::names::{NameAllocator, joined};
use super::runtime::{RuntimeEncoding, rate_per_tick, windows};
use super::{Shared, status};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::{Assignment, BinOp, Effect, Expr as MExpr, UnOp};
use crate::ir::{
    self, Automaton, Expr, Location, LocationId, Network, Node, Origin, Rate, Sync, Update, VarId,
    VarKind, VarOrigin,
};
use crate::model::{
    Achieve, ConcurrentModule, Detect, Distribution, FailureMode, Given, Initially, Maintain,
    Observe, Plp, PlpBody, Termination, VarType,
};

/// One uniform-like window of a timed location.
struct Window {
    invariant: Option<Expr>,
    rate: Option<Rate>,
    exit: Option<Expr>,
    updates: Vec<Update>,
    weight: u64,
    /// The window is `[0, 0]`: the phase ends in the instant it begins,
    /// so its location is committed (its end is a zero-time step of the
    /// instant, settled before the instant's judgements).
    instant: bool,
}

/// A timed phase: one or more timed locations with a common entry.
struct Phase {
    locs: Vec<(LocationId, Option<Expr>)>,
    entry: Node,
    entry_updates: Vec<Update>,
}

/// The locations and preconditions every kind of PLP shares.
struct Frame {
    /// Where a start leads.
    start: LocationId,
    /// The preconditions, all together.
    pre: Expr,
    /// Where the run's main work ends.
    main_done: LocationId,
    /// Where the run reports it is done.
    end: LocationId,
}

/// A maintain PLP's termination timeouts.
struct Timeouts {
    /// The success timeouts, in ticks.
    ok: Vec<i64>,
    /// The failure timeouts, in ticks.
    fail: Vec<i64>,
    /// The failure termination trap, if there are failure conditions or
    /// timeouts.
    trap: Option<LocationId>,
}
/// A condition a run is judged by, and where it leads when it holds.
#[derive(Clone)]
struct Watcher {
    /// The condition for a run judged on entry, in the instant it starts.
    on_entry: Expr,
    /// The condition for a run judged while it runs.
    running: Expr,
    target: LocationId,
    updates: Vec<Update>,
}

impl Watcher {
    /// A watcher whose condition is the same on entry and while running.
    fn new(guard: Expr, target: LocationId, updates: Vec<Update>) -> Watcher {
        Watcher {
            on_entry: guard.clone(),
            running: guard,
            target,
            updates,
        }
    }
}

/// Whether a PLP has conditions that are judged while it runs (and so a
/// `check` location): concurrency conditions and modules, a complete
/// mutex, resources, termination conditions, a maintained or detected
/// condition. Translation declares the `settle` channel when one has.
pub(super) fn has_constraints(p: &Plp) -> bool {
    !p.concurrency_conditions.is_empty()
        || !p.concurrent_modules.is_empty()
        || p.complete_mutex
        || !p.resources.is_empty()
        || match &p.body {
            PlpBody::Achieve(a) => {
                !a.success_termination.is_empty() || !a.failure_termination.is_empty()
            }
            PlpBody::Maintain(_) | PlpBody::Detect(_) => true,
            PlpBody::Observe(o) => !o.failure_termination.is_empty(),
        }
}

/// Where a PLP's own declarations (its runtime sample variable) go.
enum Declarer<'d> {
    /// Declared at once.
    Now(&'d mut NameAllocator, &'d mut Network),
    /// Not possible in this pass: noted, and the PLP is translated again
    /// with [`Declarer::Now`].
    Deferred { needed: bool },
}

struct PlpCx<'c, 's, 'w> {
    cx: &'c Shared<'s>,
    diags: Diagnostics,
    declarer: Declarer<'c>,
    b: AutomatonBuilder<'w>,
    i: usize,
    plp: &'s Plp,
    path: ModelPath,
    clock: ir::ClockId,
    status: VarId,
    sample: Option<VarId>,
    /// Updates when a run starts (status, the running count).
    start_updates: Vec<Update>,
    /// Updates that end a run (the running count).
    release: Vec<Update>,
    /// Updates that take the resources, on the way into `check`.
    take: Vec<Update>,
    /// Updates that give the resources back, when a run that holds them ends.
    give_back: Vec<Update>,
    /// Updates on every edge out of `check`: the run is no longer one
    /// that starts in this instant (the resources' `fresh` counters).
    judged: Vec<Update>,
    traps: Vec<(String, LocationId)>,
    wait: Option<LocationId>,
    start: Option<LocationId>,
}

/// The automaton of PLP `i` and its diagnostics, translated from the shared
/// context alone (so PLPs can be translated in parallel); `None` when the PLP
/// declares a variable of its own, which [`translate_plp_declaring`] does.
pub(super) fn translate_plp(
    cx: &Shared<'_>,
    watched: &HashSet<VarId>,
    i: usize,
    plp: &Plp,
) -> Option<(Automaton, Diagnostics)> {
    match translate_one(cx, watched, i, plp, Declarer::Deferred { needed: false }) {
        (_, _, Declarer::Deferred { needed: true }) => None,
        (aut, diags, _) => Some((aut, diags)),
    }
}

/// The automaton of PLP `i` and its diagnostics, declaring what it needs in
/// `net`; call in PLP order, so declarations keep their order.
pub(super) fn translate_plp_declaring(
    cx: &Shared<'_>,
    watched: &HashSet<VarId>,
    i: usize,
    plp: &Plp,
    alloc: &mut NameAllocator,
    net: &mut Network,
) -> (Automaton, Diagnostics) {
    let (aut, diags, _) = translate_one(cx, watched, i, plp, Declarer::Now(alloc, net));
    (aut, diags)
}

fn translate_one<'d>(
    cx: &'d Shared<'_>,
    watched: &HashSet<VarId>,
    i: usize,
    plp: &'d Plp,
    declarer: Declarer<'d>,
) -> (Automaton, Diagnostics, Declarer<'d>) {
    let info = &cx.plps[i];
    let aut = Automaton::new(
        info.aut_name.clone(),
        Origin::Plp {
            name: plp.name.clone(),
        },
    );
    let mut p = PlpCx {
        b: AutomatonBuilder::new(aut, watched, cx.changed),
        i,
        plp,
        path: ModelPath::plp(&plp.name),
        clock: info.clock,
        status: info.status,
        sample: None,
        start_updates: Vec::new(),
        release: Vec::new(),
        take: Vec::new(),
        give_back: Vec::new(),
        judged: Vec::new(),
        traps: Vec::new(),
        wait: None,
        start: None,
        cx,
        diags: Diagnostics::new(),
        declarer,
    };
    p.build(info);
    (p.b.finish(), p.diags, p.declarer)
}

fn set(v: VarId, value: i64) -> Update {
    Update::assign(v, Expr::Int(value))
}

fn add(v: VarId, delta: i64) -> Update {
    Update::assign(v, Expr::var(v) + Expr::Int(delta))
}

impl PlpCx<'_, '_, '_> {
    fn field(&self, name: impl Into<Cow<'static, str>>) -> ModelPath {
        self.path.clone().field(name)
    }

    /// A maintain's termination list: its conditions, and its time-outs in ticks.
    fn terminations(&mut self, ts: &[Termination], field: &'static str) -> (Vec<Expr>, Vec<i64>) {
        let mut conditions = Vec::new();
        let mut timeouts = Vec::new();
        for (k, t) in ts.iter().enumerate() {
            let path = self.field(field).index(k);
            match t {
                Termination::When(c) => {
                    conditions.push(self.cx.condition(&mut self.diags, c, Some(self.i), &path));
                }
                Termination::After(d) => timeouts.push(self.cx.ticks(&mut self.diags, *d, &path)),
            }
        }
        (conditions, timeouts)
    }

    fn cond(&mut self, e: &MExpr, field: &'static str) -> Expr {
        let path = self.field(field);
        self.cx.condition(&mut self.diags, e, Some(self.i), &path)
    }

    fn conds<'e>(
        &mut self,
        es: impl IntoIterator<Item = &'e MExpr>,
        field: &'static str,
    ) -> Vec<Expr> {
        es.into_iter()
            .enumerate()
            .map(|(k, e)| {
                let at = self.field(field).index(k);
                self.cx.condition(&mut self.diags, e, Some(self.i), &at)
            })
            .collect()
    }

    /// A trap location, created on first use.
    fn trap(&mut self, name: &str, element: &str) -> LocationId {
        if let Some((_, l)) = self.traps.iter().find(|(n, _)| n == name) {
            return *l;
        }
        let l = self
            .b
            .loc_for(Location::normal(name.to_string()), "trap", element);
        self.traps.push((name.to_string(), l));
        l
    }

    /// The updates of a failure into `trap`: the run ends (giving back its
    /// resources when it `holds` them: from `check` on) and the status
    /// records which failure it was.
    fn fail_updates(&self, trap: LocationId, holds: bool) -> Vec<Update> {
        let mut u = self.release.clone();
        if holds {
            u.extend(self.give_back.iter().cloned());
        }
        u.push(self.failed_status(trap));
        u
    }

    /// `status = 3 + k` for the failure `k` that `trap` stands for.
    fn failed_status(&self, trap: LocationId) -> Update {
        let failures = &self.cx.plps[self.i].failures;
        let code = self
            .traps
            .iter()
            .find(|(_, l)| *l == trap)
            .and_then(|(name, _)| failures.code(failure_of_trap(name)))
            .unwrap_or(0);
        set(self.status, status::failed(code))
    }

    fn assignments(
        &mut self,
        list: &[Assignment],
        field: impl Into<Cow<'static, str>>,
    ) -> Vec<Update> {
        let path = self.field(field);
        let mut out = Vec::new();
        for (k, a) in list.iter().enumerate() {
            let p = path.clone().index(k);
            if let Some(u) = self.assignment(a, None, &p) {
                out.push(u);
            }
        }
        out
    }

    fn assignment(
        &mut self,
        a: &Assignment,
        when: Option<&Expr>,
        path: &ModelPath,
    ) -> Option<Update> {
        let (v, kind) = self
            .cx
            .target(&mut self.diags, &a.target, Some(self.i), path)?;
        let value = self
            .cx
            .value_for(&mut self.diags, &a.value, kind, Some(self.i), path);
        let value = match when {
            None => value,
            Some(c) => Expr::cond(c.clone(), value, Expr::var(v)),
        };
        Some(Update::assign(v, value))
    }

    fn effects(
        &mut self,
        fx: &[Effect],
        when: Option<Expr>,
        path: &ModelPath,
        out: &mut Vec<Update>,
    ) {
        for (k, e) in fx.iter().enumerate() {
            let p = path.clone().index(k);
            match e {
                Effect::Assign(a) => {
                    if let Some(u) = self.assignment(a, when.as_ref(), &p) {
                        out.push(u);
                    }
                }
                Effect::When { condition, effects } => {
                    let c = self
                        .cx
                        .condition(&mut self.diags, condition, Some(self.i), &p);
                    let c = match &when {
                        None => c,
                        Some(w) => and(w.clone(), c),
                    };
                    self.effects(effects, Some(c), &p, out);
                }
                Effect::Forall {
                    var,
                    lo,
                    hi,
                    effects,
                } => {
                    let bounds = [lo, hi].map(|e| {
                        let v = self
                            .cx
                            .value_for(&mut self.diags, e, Kind::Int, Some(self.i), &p);
                        match v {
                            Expr::Int(x) => Some(x),
                            _ => None,
                        }
                    });
                    let [Some(lo), Some(hi)] = bounds else {
                        self.diags.push(
                            Diagnostic::error(
                                Code::TranslateExpr,
                                format!("the domain of `{var}` is not a constant integer range"),
                            )
                            .at(p.clone())
                            .with_help("quantify over literals or named constants"),
                        );
                        continue;
                    };
                    for v in lo..=hi.min(lo.saturating_add(10_000)) {
                        let substituted: Vec<Effect> = effects
                            .iter()
                            .map(|e| crate::expr::substitute_effect(e, var, &MExpr::num(v)))
                            .collect();
                        self.effects(&substituted, when.clone(), &p, out);
                    }
                }
            }
        }
    }

    fn sample_var(&mut self) -> VarId {
        if let Some(v) = self.sample {
            return v;
        }
        let v = match &mut self.declarer {
            Declarer::Now(alloc, net) => {
                let name = alloc.claim(format!("{}_d", self.plp.name));
                net.add_var(
                    ir::VarDecl::new(name, VarKind::Double { init: 0.0 }).with_origin(
                        VarOrigin::Runtime {
                            plp: self.plp.name.clone(),
                        },
                    ),
                )
            }
            Declarer::Deferred { needed } => {
                // Any id will do: this attempt is thrown away.
                *needed = true;
                VarId::from_index(0)
            }
        };
        self.sample = Some(v);
        v
    }

    /// The windows of one distribution, with extra upper bounds `t <= T`.
    fn windows(&mut self, d: &Distribution, bounds: &[i64], path: &ModelPath) -> Vec<Window> {
        let t = Expr::clock(self.clock);
        let extra = all(bounds.iter().map(|b| t.clone().le(Expr::Int(*b))));
        let scale = self.cx.scales.time;
        let window = |inv: Option<Expr>,
                      exit: Option<Expr>,
                      updates: Vec<Update>,
                      weight: u64,
                      instant: bool| Window {
            invariant: match inv {
                Some(i) => Some(and(i, extra.clone())),
                None if bounds.is_empty() => None,
                None => Some(extra.clone()),
            },
            rate: None,
            exit,
            updates,
            weight,
            instant,
        };
        match *d {
            Distribution::Uniform { lo, hi } => {
                let (lo, hi) = (
                    self.cx.ticks(&mut self.diags, lo, path),
                    self.cx.ticks(&mut self.diags, hi, path),
                );
                let exit = (lo > 0).then(|| t.clone().ge(Expr::Int(lo)));
                vec![window(
                    Some(t.clone().le(Expr::Int(hi))),
                    exit,
                    Vec::new(),
                    1,
                    hi == 0,
                )]
            }
            Distribution::Constant { value } => {
                let c = self.cx.ticks(&mut self.diags, value, path);
                vec![window(
                    Some(t.clone().le(Expr::Int(c))),
                    (c > 0).then(|| t.clone().ge(Expr::Int(c))),
                    Vec::new(),
                    1,
                    c == 0,
                )]
            }
            Distribution::Exponential { rate } if bounds.is_empty() => {
                match rate_per_tick(rate, scale) {
                    Some((num, den)) if num > 0 => vec![Window {
                        invariant: None,
                        rate: Some(Rate::new(num, den)),
                        exit: None,
                        updates: Vec::new(),
                        weight: 1,
                        instant: false,
                    }],
                    _ => {
                        self.diags.push(
                            Diagnostic::error(
                                Code::InexactNumber,
                                format!("the rate {rate} cannot be written as a rate per tick"),
                            )
                            .at(path.clone())
                            .with_help("use a positive rate with at most 9 digits after the point"),
                        );
                        Vec::new()
                    }
                }
            }
            _ => match self.cx.options.runtime {
                RuntimeEncoding::Discretised { windows: k }
                    if !matches!(d, Distribution::Exponential { .. }) =>
                {
                    windows(d, k, scale as f64)
                        .into_iter()
                        .map(|w| {
                            window(
                                Some(t.clone().le(Expr::Int(w.hi))),
                                (w.lo > 0).then(|| t.clone().ge(Expr::Int(w.lo))),
                                Vec::new(),
                                w.weight,
                                w.hi == 0,
                            )
                        })
                        .collect()
                }
                _ => {
                    let s = self.sample_var();
                    let sv = Expr::var(s);
                    let sf = scale as f64;
                    let draw = match *d {
                        Distribution::Normal { mean, sd } => Expr::random_normal(
                            Expr::double(mean.to_f64() * sf),
                            Expr::double(sd.to_f64() * sf),
                        ),
                        Distribution::Gamma { shape, scale: th } => Expr::random_gamma(
                            Expr::double(shape.to_f64()),
                            Expr::double(th.to_f64() * sf),
                        ),
                        Distribution::LogNormal { mu, sigma } => {
                            Expr::exp(Expr::random_normal(
                                Expr::double(mu.to_f64()),
                                Expr::double(sigma.to_f64()),
                            )) * Expr::double(sf)
                        }
                        Distribution::Exponential { rate } => {
                            // -ln(1 - U) / λ, in ticks.
                            -(Expr::ln(Expr::double(1.0) - Expr::random(Expr::double(1.0))))
                                * Expr::double(sf / rate.to_f64())
                        }
                        Distribution::Uniform { .. } | Distribution::Constant { .. } => {
                            Expr::double(0.0)
                        }
                    };
                    let clamp = Expr::cond(
                        sv.clone().lt(Expr::double(0.0)),
                        Expr::double(0.0),
                        sv.clone(),
                    );
                    vec![window(
                        Some(t.clone().le(sv.clone())),
                        Some(t.clone().ge(sv)),
                        vec![Update::assign(s, draw), Update::assign(s, clamp)],
                        1,
                        false,
                    )]
                }
            },
        }
    }

    /// Builds a timed phase for a runtime; a run in it `holds` its
    /// resources or not.
    fn phase(
        &mut self,
        name: &str,
        runtime: &Given<Distribution>,
        bounds: &[i64],
        field: &'static str,
        holds: bool,
    ) -> Phase {
        let path = self.field(field);
        let reset = Update::reset(self.clock);
        let cases: Vec<(Option<Expr>, &Distribution)> = match runtime {
            Given::Always(d) => vec![(None, d)],
            Given::Cases(cs) => cs
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let g = self.cx.condition(
                        &mut self.diags,
                        &c.when,
                        Some(self.i),
                        &path.clone().index(k),
                    );
                    (Some(g), &c.then)
                })
                .collect(),
        };
        let mut per_case: Vec<Vec<Window>> = Vec::new();
        for (k, (_, d)) in cases.iter().enumerate() {
            let ws = if runtime.is_fixed() {
                self.windows(d, bounds, &path)
            } else {
                self.windows(d, bounds, &path.clone().index(k))
            };
            per_case.push(ws);
        }
        let total: usize = per_case.iter().map(Vec::len).sum();
        let mut locs = Vec::new();
        let mut made: Vec<Vec<LocationId>> = Vec::new();
        for ws in &per_case {
            let mut ids = Vec::new();
            for w in ws {
                let lname = if locs.is_empty() {
                    name.to_string()
                } else {
                    format!("{name}_{}", locs.len())
                };
                let mut l = if w.instant {
                    Location::committed(lname)
                } else {
                    Location::normal(lname)
                };
                if let Some(inv) = w.invariant.as_ref().filter(|_| !w.instant) {
                    l = l.with_invariant(inv.clone());
                }
                if let Some(r) = w.rate {
                    l = l.with_rate(r);
                }
                let id = self.b.loc_for(l, "timed", field);
                locs.push((id, w.exit.clone()));
                ids.push(id);
            }
            made.push(ids);
        }
        if total == 0 {
            let id = self
                .b
                .loc_for(Location::urgent(name.to_string()), "timed", field);
            return Phase {
                locs: vec![(id, None)],
                entry: id.into(),
                entry_updates: vec![reset],
            };
        }
        if runtime.is_fixed() && total == 1 {
            let mut entry_updates = vec![reset];
            entry_updates.extend(per_case[0][0].updates.iter().cloned());
            return Phase {
                entry: locs[0].0.into(),
                locs,
                entry_updates,
            };
        }
        // A committed setup step picks the case (first match) and the window.
        let setup = self.b.loc_for(
            Location::committed(format!("{name}_setup")),
            "runtime setup",
            field,
        );
        let mut earlier: Vec<Expr> = Vec::new();
        for (k, ((g, _), ws)) in cases.iter().zip(&per_case).enumerate() {
            let guard = match g {
                None => Expr::Bool(true),
                Some(g) => and(g.clone(), not(any(earlier.iter().cloned()))),
            };
            if let Some(g) = g {
                earlier.push(g.clone());
            }
            let ids = &made[k];
            if ws.len() == 1 {
                self.b.edge(
                    setup,
                    ids[0],
                    EdgeSpec::guard(guard).with_updates(ws[0].updates.iter().cloned()),
                );
            } else {
                let bp = self.b.branchpoint("runtime window");
                self.b.edge(setup, bp, EdgeSpec::guard(guard));
                for (w, id) in ws.iter().zip(ids) {
                    self.b.edge(
                        bp,
                        *id,
                        EdgeSpec::updates(w.updates.clone()).with_weight(w.weight),
                    );
                }
            }
        }
        if !runtime.is_fixed() {
            let none = not(any(earlier));
            let trap = self.trap("trap_no_runtime", field);
            let fail = self.fail_updates(trap, holds);
            self.b
                .edge(setup, trap, EdgeSpec::guard(none).with_updates(fail));
        }
        Phase {
            locs,
            entry: setup.into(),
            entry_updates: vec![reset],
        }
    }

    /// The watchers of the running phase common to all kinds.
    fn common_watchers(&mut self) -> Vec<Watcher> {
        let mut out = Vec::new();
        let conds = self.conds(&self.plp.concurrency_conditions, "concurrency_conditions");
        let mut k = 0usize;
        for c in conds {
            let trap = self.trap(&format!("trap_concurrent_{k}"), "concurrency condition");
            out.push(Watcher::new(not(c), trap, self.fail_updates(trap, true)));
            k += 1;
        }
        for m in &self.plp.concurrent_modules {
            let Some(&j) = self.cx.plp_index.get(m.plp()) else {
                self.diags.push(
                    Diagnostic::error(Code::UnknownPlp, format!("no PLP named `{}`", m.plp()))
                        .at(self.field("concurrent_modules"))
                        .with_help("name a PLP of the system"),
                );
                continue;
            };
            let st = Expr::var(self.cx.plps[j].status);
            let guard = match m {
                ConcurrentModule::Parallel(_) => st.not_equals(Expr::Int(status::RUNNING)),
                ConcurrentModule::Mutex(_) => st.equals(Expr::Int(status::RUNNING)),
            };
            let trap = self.trap(&format!("trap_concurrent_{k}"), m.plp());
            out.push(Watcher::new(guard, trap, self.fail_updates(trap, true)));
            k += 1;
        }
        if self.plp.complete_mutex
            && let Some(count) = self.cx.running_count
        {
            let trap = self.trap(&format!("trap_concurrent_{k}"), "complete mutex");
            out.push(Watcher::new(
                Expr::var(count).gt(Expr::Int(1)),
                trap,
                self.fail_updates(trap, true),
            ));
        }
        // A run that starts in this instant loses a resource only when the
        // runs starting with it take more than its capacity; the runs that
        // held it before lose it whenever it is over capacity, so a
        // newcomer takes it from them.
        for (r, req) in self.plp.resources.iter().enumerate() {
            if let Some((rv, _)) = self.cx.resource_take(&req.resource, req.usage) {
                let trap = self.trap(&format!("trap_resource_{r}"), &req.resource);
                let cap = Expr::Int(rv.capacity);
                out.push(Watcher {
                    on_entry: Expr::var(rv.fresh).gt(cap.clone()),
                    running: Expr::var(rv.used).gt(cap),
                    target: trap,
                    updates: self.fail_updates(trap, true),
                });
            }
        }
        out
    }

    /// The judgement of a run by its watchers, once each instant has
    /// settled: `check` on entry (urgent), and for each running location
    /// `l` a `l_recheck` (urgent) that `l` enters on `changed?` when some
    /// watcher's condition holds. Both are left only on `settle`, which
    /// every run waiting in one of them sends or receives: so all the runs
    /// are judged together, on the same settled state, after every
    /// committed step of the instant (urgent locations yield to committed
    /// ones). The resources are taken on the way into `check` (the updates
    /// returned with it).
    fn watch(
        &mut self,
        watchers: &[Watcher],
        locs: &[LocationId],
        then: Node,
        then_updates: Vec<Update>,
    ) -> (Node, Vec<Update>) {
        if watchers.is_empty() {
            return (then, then_updates);
        }
        let check = self.b.loc(Location::urgent("check"), "check on entry");
        let judged = self.judged.clone();
        let on_entry: Vec<(Expr, LocationId, Vec<Update>)> = watchers
            .iter()
            .map(|w| {
                let mut u = w.updates.clone();
                u.extend(judged.iter().cloned());
                (w.on_entry.clone(), w.target, u)
            })
            .collect();
        let mut ok_updates = then_updates;
        ok_updates.extend(judged);
        self.judge(check, &on_entry, then, ok_updates);
        let running: Vec<(Expr, LocationId, Vec<Update>)> = watchers
            .iter()
            .map(|w| (w.running.clone(), w.target, w.updates.clone()))
            .collect();
        let any_violated = any(watchers.iter().map(|w| w.running.clone()));
        for &l in locs {
            let name = match self.b.aut.location(l) {
                Some(loc) => joined(&[loc.name(), "_recheck"]),
                None => continue,
            };
            let recheck = self.b.loc(Location::urgent(name), "recheck");
            if let Some(changed) = self.b.changed() {
                self.b.edge(
                    l,
                    recheck,
                    EdgeSpec::guard(any_violated.clone()).with_sync(Sync::recv(changed)),
                );
            }
            self.judge(recheck, &running, l.into(), Vec::new());
        }
        (check.into(), self.take.clone())
    }

    /// The edges that leave `from` once the instant has settled: to each
    /// case's target when its condition holds, else to `ok`; each once as
    /// the sender of `settle!` and once as a receiver of `settle?`.
    fn judge(
        &mut self,
        from: LocationId,
        cases: &[(Expr, LocationId, Vec<Update>)],
        ok: Node,
        ok_updates: Vec<Update>,
    ) {
        let ok_guard = not(any(cases.iter().map(|(g, _, _)| g.clone())));
        let syncs = match self.cx.settle {
            Some(c) => vec![Some(Sync::send(c)), Some(Sync::recv(c))],
            None => vec![None],
        };
        for sync in syncs {
            for (guard, target, updates) in cases {
                let mut spec = EdgeSpec::guard(guard.clone()).with_updates(updates.iter().cloned());
                if let Some(y) = sync.clone() {
                    spec = spec.with_sync(y);
                }
                self.b.edge(from, *target, spec);
            }
            let mut spec =
                EdgeSpec::guard(ok_guard.clone()).with_updates(ok_updates.iter().cloned());
            if let Some(y) = sync {
                spec = spec.with_sync(y);
            }
            self.b.edge(from, ok, spec);
        }
    }

    /// The probabilities of each case of the initial choice.
    fn outcome_cases(
        &mut self,
        success: &Given<Decimal>,
        modes: &[FailureMode],
        general: Option<&Given<Decimal>>,
        field: &'static str,
    ) -> Vec<(Option<MExpr>, Vec<Decimal>)> {
        // The case list comes from the first conditional probability.
        let mut all_given: Vec<&Given<Decimal>> = vec![success];
        all_given.extend(modes.iter().map(|m| &m.probability));
        all_given.extend(general);
        let conditions: Option<Vec<MExpr>> = all_given.iter().find_map(|g| match g {
            Given::Cases(cs) => Some(cs.iter().map(|c| c.when.clone()).collect()),
            Given::Always(_) => None,
        });
        let pick = |g: &Given<Decimal>, cond: Option<&MExpr>| -> Option<Decimal> {
            match (g, cond) {
                (Given::Always(p), _) => Some(*p),
                (Given::Cases(cs), Some(c)) => cs.iter().find(|x| &x.when == c).map(|x| x.then),
                (Given::Cases(_), None) => None,
            }
        };
        let conds: Vec<Option<MExpr>> = match conditions {
            None => vec![None],
            Some(cs) => cs.into_iter().map(Some).collect(),
        };
        let mut out = Vec::new();
        for c in conds {
            let mut probs = Vec::new();
            for g in &all_given {
                match pick(g, c.as_ref()) {
                    Some(p) => probs.push(p),
                    None => {
                        self.diags.push(
                            Diagnostic::error(
                                Code::ConditionMismatch,
                                format!(
                                    "a probability of `{}` has no case for the condition `{}`",
                                    self.plp.name,
                                    c.as_ref().map_or_else(String::new, ToString::to_string)
                                ),
                            )
                            .at(self.field(field))
                            .with_help("give every conditional probability the same conditions, or make it unconditional"),
                        );
                        probs.push(Decimal::ZERO);
                    }
                }
            }
            if general.is_none() {
                let used: Decimal = probs.iter().copied().sum();
                let rest = Decimal::ONE - used;
                probs.push(if rest.is_negative() {
                    Decimal::ZERO
                } else {
                    rest
                });
            }
            out.push((c, probs));
        }
        out
    }

    /// Exact integer weights for probabilities.
    fn weights(&mut self, probs: &[Decimal], field: &'static str) -> Vec<u64> {
        let scale = Decimal::common_scale(probs.iter().copied());
        let path = self.field(field);
        probs
            .iter()
            .map(|p| {
                let w = p.scaled_to(scale).unwrap_or(0).max(0);
                u64::try_from(self.cx.int32(
                    &mut self.diags,
                    w,
                    format_args!("the weight of {p}"),
                    &path,
                ))
                .unwrap_or(0)
            })
            .collect()
    }

    /// Builds the PLP's automaton: its counters and resources, the frame
    /// every kind shares (waiting, started, preconditions), the body of its
    /// kind, then the reports of its failures.
    fn build(&mut self, info: &super::PlpInfo) {
        let plp = self.plp;
        self.counters_and_resources();
        let frame = self.frame(info);
        match &plp.body {
            PlpBody::Achieve(a) => self.achieve(a, &frame, info),
            PlpBody::Maintain(m) => self.maintain(m, &frame, info),
            PlpBody::Observe(o) => self.observe(o, &frame, info),
            PlpBody::Detect(d) => self.detect(d, &frame, info),
        }
        self.report_failures(info);
    }

    /// The start's status and running count updates, and the updates that
    /// take, give back and judge each resource the PLP uses; an unknown
    /// resource is reported.
    fn counters_and_resources(&mut self) {
        self.start_updates.push(set(self.status, status::RUNNING));
        if let Some(c) = self.cx.running_count {
            self.start_updates.push(add(c, 1));
            self.release.push(add(c, -1));
        }
        for req in &self.plp.resources {
            match self.cx.resource_take(&req.resource, req.usage) {
                Some((rv, q)) => {
                    self.take.push(add(rv.used, q));
                    self.take.push(add(rv.fresh, q));
                    self.give_back.push(add(rv.used, -q));
                    self.judged.push(add(rv.fresh, -q));
                }
                None => self.diags.push(
                    Diagnostic::error(
                        Code::UnknownResource,
                        format!("no resource named `{}`", req.resource),
                    )
                    .at(self.field("resources"))
                    .with_help("declare the resource in the system"),
                ),
            }
        }
    }

    /// The locations every kind of PLP has (waiting for a start, started,
    /// run finished, reporting done) and the preconditions, whose failure
    /// leads to their trap.
    fn frame(&mut self, info: &super::PlpInfo) -> Frame {
        let wait = self.b.loc(Location::normal("wait"), "waiting for a start");
        self.b.aut.set_initial(wait);
        let start = self.b.loc(Location::committed("start"), "started");
        self.b
            .edge(wait, start, EdgeSpec::sync(Sync::recv(info.start)));
        self.wait = Some(wait);
        self.start = Some(start);
        let main_done = self.b.loc(Location::committed("main_done"), "run finished");
        let end = self.b.loc(Location::committed("end"), "reporting done");
        let pre = all(self.conds(&self.plp.preconditions, "preconditions"));
        if pre != Expr::Bool(true) {
            let trap = self.trap("trap_precondition", "preconditions");
            self.b.edge(
                start,
                trap,
                EdgeSpec::guard(not(pre.clone())).with_updates([self.failed_status(trap)]),
            );
        }
        Frame {
            start,
            pre,
            main_done,
            end,
        }
    }

    /// The common watchers, then one for the failure termination conditions
    /// `conds` (if any), leading to their trap.
    fn watchers_failing_on(&mut self, conds: &[MExpr]) -> Vec<Watcher> {
        let mut watchers = self.common_watchers();
        if !conds.is_empty() {
            let f = any(self.conds(conds, "failure_termination"));
            let trap = self.trap("trap_failure_termination", "failure termination");
            watchers.push(Watcher::new(f, trap, self.fail_updates(trap, true)));
        }
        watchers
    }

    /// The main phase, timed by `runtime` and exiting to `main_done`, and
    /// the entry into it through the `watchers`.
    fn watched_main(
        &mut self,
        runtime: &Given<Distribution>,
        watchers: &[Watcher],
        main_done: LocationId,
    ) -> (Node, Vec<Update>) {
        let main = self.phase("main", runtime, &[], "runtime_success", true);
        self.exits(&main, main_done, Vec::new());
        let locs: Vec<LocationId> = main.locs.iter().map(|(l, _)| *l).collect();
        self.watch(watchers, &locs, main.entry, main.entry_updates.clone())
    }

    /// An achieve PLP: its outcomes decided at the start, the main phase
    /// watched by its termination conditions, then its goal.
    fn achieve(&mut self, a: &Achieve, frame: &Frame, info: &super::PlpInfo) {
        let cases = self.outcome_cases(
            &a.success,
            &a.failure_modes,
            a.general_failure.as_ref(),
            "success",
        );
        let mut watchers = self.watchers_failing_on(&a.failure_termination);
        if !a.success_termination.is_empty() {
            let s = any(self.conds(&a.success_termination, "success_termination"));
            watchers.push(Watcher::new(s, frame.main_done, Vec::new()));
        }
        let entry = self.watched_main(&a.runtime_success, &watchers, frame.main_done);
        let runtimes = (&a.runtime_success, a.runtime_failure.as_ref());
        self.start_choice(
            frame.start,
            &frame.pre,
            cases,
            entry,
            &a.failure_modes,
            runtimes,
        );
        let mut fin = self.assignments(&a.goal, "goal");
        self.finish(frame.main_done, frame.end, &mut fin, info);
    }

    /// A maintain PLP: its outcomes decided at the start, the maintained
    /// condition made true (at once or after a phase), then the main phase
    /// watched by it and by the termination conditions and timeouts.
    fn maintain(&mut self, m: &Maintain, frame: &Frame, info: &super::PlpInfo) {
        let main_done = frame.main_done;
        let cases = self.outcome_cases(
            &m.success,
            &m.failure_modes,
            m.general_failure.as_ref(),
            "success",
        );
        let (watchers, timeouts) = self.maintain_watchers(m, main_done);
        let bounds: Vec<i64> = timeouts.ok.iter().chain(&timeouts.fail).copied().collect();
        let main = self.phase("main", &m.runtime_success, &bounds, "runtime_success", true);
        self.exits(&main, main_done, Vec::new());
        self.timeout_edges(&main, main_done, &timeouts);
        let locs: Vec<LocationId> = main.locs.iter().map(|(l, _)| *l).collect();
        let mut establish = self.maintained_assignments(&m.maintained);
        let (entry, entry_updates) = match &m.initially {
            Initially::True => {
                // Make the condition true first, then check it with the rest.
                let (entry, updates) =
                    self.watch(&watchers, &locs, main.entry, main.entry_updates.clone());
                establish.extend(updates);
                (entry, establish)
            }
            Initially::After(dist) => {
                let (check, check_updates) =
                    self.watch(&watchers, &locs, main.entry, main.entry_updates.clone());
                let wait_true = self.phase("wait_maintain_true", dist, &[], "initially", false);
                let mut exit_updates = establish;
                exit_updates.extend(check_updates);
                self.exits(&wait_true, check, exit_updates);
                (wait_true.entry, wait_true.entry_updates.clone())
            }
        };
        let runtimes = (&m.runtime_success, m.runtime_failure.as_ref());
        self.start_choice(
            frame.start,
            &frame.pre,
            cases,
            (entry, entry_updates),
            &m.failure_modes,
            runtimes,
        );
        let mut fin = Vec::new();
        self.finish(main_done, frame.end, &mut fin, info);
    }

    /// A maintain PLP's watchers (the common ones, the maintained condition
    /// failing into its trap, the failure and success termination
    /// conditions) and its termination timeouts.
    fn maintain_watchers(
        &mut self,
        m: &Maintain,
        main_done: LocationId,
    ) -> (Vec<Watcher>, Timeouts) {
        let mut watchers = self.common_watchers();
        let maintained = self.cond(&m.maintained, "maintained");
        let trap_m = self.trap("trap_maintained", "maintained condition");
        watchers.push(Watcher::new(
            not(maintained),
            trap_m,
            self.fail_updates(trap_m, true),
        ));
        let (succ, ok) = self.terminations(&m.success_termination, "success_termination");
        let (failc, fail) = self.terminations(&m.failure_termination, "failure_termination");
        let trap = (!failc.is_empty() || !fail.is_empty())
            .then(|| self.trap("trap_failure_termination", "failure termination"));
        if let Some(trap) = trap
            && !failc.is_empty()
        {
            watchers.push(Watcher::new(
                any(failc),
                trap,
                self.fail_updates(trap, true),
            ));
        }
        if !succ.is_empty() {
            watchers.push(Watcher::new(any(succ), main_done, Vec::new()));
        }
        (watchers, Timeouts { ok, fail, trap })
    }

    /// The timeout edges from each location of the main phase: to
    /// `main_done` for a success timeout, to the failure termination trap
    /// for a failure one.
    fn timeout_edges(&mut self, main: &Phase, main_done: LocationId, timeouts: &Timeouts) {
        let t = Expr::clock(self.clock);
        for &(l, _) in &main.locs {
            for &to in &timeouts.ok {
                self.b
                    .edge(l, main_done, EdgeSpec::guard(t.clone().ge(Expr::Int(to))));
            }
            if let Some(trap) = timeouts.trap {
                for &to in &timeouts.fail {
                    self.b.edge(
                        l,
                        trap,
                        EdgeSpec::guard(t.clone().ge(Expr::Int(to)))
                            .with_updates(self.fail_updates(trap, true)),
                    );
                }
            }
        }
    }

    /// An observe PLP: whether the observation fails decided at the start,
    /// the main phase (or the failure phase), then the observation written.
    fn observe(&mut self, o: &Observe, frame: &Frame, info: &super::PlpInfo) {
        let success: Given<Decimal> = o.failure_to_observe.map(|p| Decimal::ONE - *p);
        let mut cases = self.outcome_cases(&success, &[], None, "failure_to_observe");
        // outcome_cases appended the remainder: [success, failure].
        for (_, probs) in &mut cases {
            probs.truncate(2);
        }
        let watchers = self.watchers_failing_on(&o.failure_termination);
        let entry = self.watched_main(&o.runtime_success, &watchers, frame.main_done);
        let failure_runtime = o.runtime_failure.as_ref().unwrap_or(&o.runtime_success);
        let failure = cases
            .iter()
            .any(|(_, p)| p.get(1).is_some_and(|x| *x > Decimal::ZERO))
            .then(|| self.failure_phase("observe", failure_runtime, Vec::new(), "runtime_failure"));
        self.decide(
            frame.start,
            &frame.pre,
            self.start_updates.clone(),
            cases,
            entry,
            vec![failure],
            "failure_to_observe",
        );
        let observed = self
            .b
            .loc(Location::committed("observed"), "observation written");
        self.observation(o, frame.main_done, observed);
        let mut fin = Vec::new();
        self.finish(observed, frame.end, &mut fin, info);
    }

    /// A detect PLP: the condition watched from the start (with false
    /// detections at their rate), then on detection a true positive (after
    /// the detection time) or a missed detection.
    fn detect(&mut self, d: &Detect, frame: &Frame, info: &super::PlpInfo) {
        let main_done = frame.main_done;
        let mut watchers = self.watchers_failing_on(&d.failure_termination);
        let c = self.cond(&d.condition, "condition");
        let detected = self
            .b
            .loc(Location::committed("detected"), "condition detected");
        watchers.push(Watcher::new(c.clone(), detected, Vec::new()));
        let main = self.detect_main(d, &c, main_done);
        let (entry, entry_updates) = self.watch(&watchers, &[main], main.into(), Vec::new());
        let mut su = self.start_updates.clone();
        su.extend(entry_updates);
        self.b.edge(
            frame.start,
            entry,
            EdgeSpec::guard(frame.pre.clone()).with_updates(su),
        );
        // True positive or missed.
        let cases = self.outcome_cases(&d.true_positive, &[], None, "true_positive");
        let success_entry = match &d.detection_time {
            None => (Node::from(main_done), Vec::new()),
            Some(dt) => {
                let ph = self.phase("detecting", dt, &[], "detection_time", true);
                self.exits(&ph, main_done, Vec::new());
                (ph.entry, ph.entry_updates.clone())
            }
        };
        let trap = self.trap("trap_missed", "missed detection");
        let missed = Outcome {
            entry: trap.into(),
            updates: self.fail_updates(trap, true),
        };
        self.decide(
            detected,
            &Expr::Bool(true),
            Vec::new(),
            cases,
            success_entry,
            vec![Some(missed)],
            "true_positive",
        );
        let mut fin = Vec::new();
        self.finish(main_done, frame.end, &mut fin, info);
    }

    /// A detect PLP's timed main location, waiting for condition `c`; with a
    /// false positive rate, it detects falsely (to `main_done`) at that rate
    /// while `c` does not hold.
    fn detect_main(&mut self, d: &Detect, c: &Expr, main_done: LocationId) -> LocationId {
        let mut main = Location::normal("main");
        let fp = d.false_positive_rate.filter(|r| !r.is_zero());
        let fp_rate = fp.and_then(|r| rate_per_tick(r, self.cx.scales.time));
        if let Some((num, den)) = fp_rate {
            main = main.with_rate(Rate::new(num, den));
        }
        let main = self.b.loc_for(main, "timed", "condition");
        if fp_rate.is_some() {
            let fpl = self
                .b
                .loc(Location::committed("false_positive"), "false detection");
            self.b.edge(main, fpl, EdgeSpec::guard(not(c.clone())));
            self.b.edge(fpl, main_done, EdgeSpec::default());
        }
        main
    }

    /// When some run of the PLP recovers from its failures, a failure is
    /// not final: each trap is a committed step that reports `failed_p!`
    /// and returns to `wait` (the status keeps the failure until the next
    /// start), so the PLP can be started again.
    fn report_failures(&mut self, info: &super::PlpInfo) {
        let (Some(failed), Some(wait)) = (info.failed, self.wait) else {
            return;
        };
        for (_, trap) in self.traps.clone() {
            if let Some(l) = self.b.aut.location_mut(trap) {
                l.kind = ir::LocationKind::Committed;
            }
            self.b.edge(trap, wait, EdgeSpec::sync(Sync::send(failed)));
        }
    }

    /// Exit edges of a phase's timed locations.
    fn exits(&mut self, phase: &Phase, to: impl Into<Node> + Copy, updates: Vec<Update>) {
        for (l, exit) in &phase.locs {
            let mut spec = EdgeSpec::updates(updates.clone());
            if let Some(g) = exit {
                spec = spec.with_guard(g.clone());
            }
            self.b.edge(*l, to.into(), spec);
        }
    }

    /// A failure phase `failure_<name>` leading to `trap_failure_<name>`.
    fn failure_phase(
        &mut self,
        name: &str,
        runtime: &Given<Distribution>,
        effects: Vec<Update>,
        field: &'static str,
    ) -> Outcome {
        let trap = self.trap(&joined(&["trap_failure_", name]), name);
        let ph = self.phase(&joined(&["failure_", name]), runtime, &[], field, false);
        let mut u = effects;
        u.extend(self.fail_updates(trap, false));
        self.exits(&ph, trap, u);
        Outcome {
            entry: ph.entry,
            updates: ph.entry_updates,
        }
    }

    /// The failure outcomes of a choice; those that no case gives a positive
    /// probability get no locations.
    fn failure_outcomes(
        &mut self,
        modes: &[FailureMode],
        runtime: &Given<Distribution>,
        cases: &[(Option<MExpr>, Vec<Decimal>)],
    ) -> Vec<Option<Outcome>> {
        let live = |j: usize| {
            cases
                .iter()
                .any(|(_, p)| p.get(j).is_some_and(|x| *x > Decimal::ZERO))
        };
        let mut out = Vec::new();
        for (k, m) in modes.iter().enumerate() {
            if live(k + 1) {
                let fx = if m.effects.is_empty() {
                    Vec::new()
                } else {
                    self.assignments(&m.effects, format!("failure_modes[{k}].effects"))
                };
                out.push(Some(self.failure_phase(
                    &m.name,
                    runtime,
                    fx,
                    "runtime_failure",
                )));
            } else {
                out.push(None);
            }
        }
        if live(modes.len() + 1) {
            out.push(Some(self.failure_phase(
                "general",
                runtime,
                Vec::new(),
                "runtime_failure",
            )));
        } else {
            out.push(None);
        }
        out
    }

    /// The start of an achieve or maintain run: success (into `success`) or
    /// one of the failure modes or the general failure, each with the failure
    /// runtime (the success runtime when none is given).
    fn start_choice(
        &mut self,
        start: LocationId,
        pre: &Expr,
        cases: Vec<(Option<MExpr>, Vec<Decimal>)>,
        success: (Node, Vec<Update>),
        modes: &[FailureMode],
        (runtime_success, runtime_failure): (&Given<Distribution>, Option<&Given<Distribution>>),
    ) {
        let failure_runtime = runtime_failure.unwrap_or(runtime_success);
        let outcomes = self.failure_outcomes(modes, failure_runtime, &cases);
        let first = self.start_updates.clone();
        self.decide(start, pre, first, cases, success, outcomes, "success");
    }

    /// The edges of a probabilistic decision from `from`: one per case of the
    /// probabilities (first match), each into a branchpoint over success and
    /// the failure outcomes, with `first_updates` on every edge leaving `from`.
    #[allow(clippy::too_many_arguments)]
    fn decide(
        &mut self,
        from: LocationId,
        pre: &Expr,
        first_updates: Vec<Update>,
        cases: Vec<(Option<MExpr>, Vec<Decimal>)>,
        success: (Node, Vec<Update>),
        failures: Vec<Option<Outcome>>,
        field: &'static str,
    ) {
        let mut outcomes = vec![Some(Outcome {
            entry: success.0,
            updates: success.1,
        })];
        outcomes.extend(failures);
        self.branch_cases(from, pre, first_updates, cases, outcomes, field);
    }

    fn branch_cases(
        &mut self,
        from: LocationId,
        pre: &Expr,
        first_updates: Vec<Update>,
        cases: Vec<(Option<MExpr>, Vec<Decimal>)>,
        outcomes: Vec<Option<Outcome>>,
        field: &'static str,
    ) {
        let mut earlier: Vec<Expr> = Vec::new();
        let conditional = cases.iter().any(|(c, _)| c.is_some());
        for (k, (c, probs)) in cases.into_iter().enumerate() {
            let cond = c.map(|c| {
                let at = self.field(field).index(k);
                self.cx.condition(&mut self.diags, &c, Some(self.i), &at)
            });
            let guard = match &cond {
                None => pre.clone(),
                Some(g) => and(
                    and(pre.clone(), g.clone()),
                    not(any(earlier.iter().cloned())),
                ),
            };
            if let Some(g) = cond {
                earlier.push(g);
            }
            let weights = self.weights(&probs, field);
            let live: Vec<(usize, &Outcome)> = (0..outcomes.len().min(weights.len()))
                .filter(|&j| weights[j] > 0)
                .filter_map(|j| outcomes[j].as_ref().map(|o| (j, o)))
                .collect();
            match live.as_slice() {
                [] => {
                    // Every probability is zero: the run cannot proceed.
                    let trap = self.trap("trap_no_outcome", field);
                    self.b.edge(
                        from,
                        trap,
                        EdgeSpec::guard(guard).with_updates([self.failed_status(trap)]),
                    );
                }
                [(_, o)] => {
                    let mut u = first_updates.clone();
                    u.extend(o.updates.iter().cloned());
                    self.b
                        .edge(from, o.entry, EdgeSpec::guard(guard).with_updates(u));
                }
                _ => {
                    let bp = self.b.branchpoint("choose");
                    self.b.edge(
                        from,
                        bp,
                        EdgeSpec::guard(guard).with_updates(first_updates.clone()),
                    );
                    for (j, o) in &live {
                        self.b.edge(
                            bp,
                            o.entry,
                            EdgeSpec::updates(o.updates.clone()).with_weight(weights[*j]),
                        );
                    }
                }
            }
        }
        if conditional {
            let none = and(pre.clone(), not(any(earlier)));
            let trap = self.trap("trap_no_condition", field);
            self.b.edge(
                from,
                trap,
                EdgeSpec::guard(none).with_updates([self.failed_status(trap)]),
            );
        }
    }

    /// The assignments that make a maintained condition true, when it is a
    /// conjunction of `x == c`, `b` and `!b`.
    fn maintained_assignments(&mut self, e: &MExpr) -> Vec<Update> {
        let mut out = Vec::new();
        let mut parts = Vec::new();
        conjuncts(e, &mut parts);
        let resolve_var = |cx: &Shared<'_>, n: &str, i: usize| {
            matches!(
                cx.resolver(Some(i))(n),
                Some(super::lower::Resolved::Var(..))
            )
        };
        let mut list = Vec::new();
        for p in parts {
            match p {
                MExpr::Var(n) if resolve_var(self.cx, n, self.i) => {
                    list.push(Assignment::new(n.clone(), true))
                }
                MExpr::Unary {
                    op: UnOp::Not,
                    expr,
                } => match &**expr {
                    MExpr::Var(n) if resolve_var(self.cx, n, self.i) => {
                        list.push(Assignment::new(n.clone(), false))
                    }
                    _ => return Vec::new(),
                },
                MExpr::Binary {
                    op: BinOp::Eq,
                    lhs,
                    rhs,
                } => match (&**lhs, &**rhs) {
                    (MExpr::Var(n), v) if resolve_var(self.cx, n, self.i) => {
                        list.push(Assignment::new(n.clone(), v.clone()))
                    }
                    (v, MExpr::Var(n)) if resolve_var(self.cx, n, self.i) => {
                        list.push(Assignment::new(n.clone(), v.clone()))
                    }
                    _ => return Vec::new(),
                },
                _ => return Vec::new(),
            }
        }
        let path = self.field("maintained");
        for a in &list {
            if let Some(u) = self.assignment(a, None, &path) {
                out.push(u);
            }
        }
        out
    }

    /// The observation result edges from `from` to `to`.
    fn observation(&mut self, o: &crate::model::Observe, from: LocationId, to: LocationId) {
        let path = self.field("output");
        let Some((out, kind)) = self
            .cx
            .target(&mut self.diags, &o.output, Some(self.i), &path)
        else {
            return;
        };
        let ty = self.output_type(&o.output);
        let truth = o.ground_truth.as_ref().map(|g| {
            let path = self.field("ground_truth");
            self.cx
                .value_for(&mut self.diags, g, kind, Some(self.i), &path)
        });
        let Some(truth) = truth else {
            for v in self.domain(&ty, &path) {
                self.b
                    .edge(from, to, EdgeSpec::updates(vec![Update::assign(out, v)]));
            }
            return;
        };
        let cases = self.outcome_cases(&o.correct, &[], None, "correct");
        let correct = Outcome {
            entry: to.into(),
            updates: vec![Update::assign(out, truth.clone())],
        };
        let wrong = if kind == Kind::Bool {
            Outcome {
                entry: to.into(),
                updates: vec![Update::assign(out, not(truth.clone()))],
            }
        } else {
            let wrong_loc = self.b.loc(
                Location::committed("observe_wrong"),
                "incorrect observation",
            );
            for v in self.domain(&ty, &path) {
                self.b.edge(
                    wrong_loc,
                    to,
                    EdgeSpec::guard(truth.clone().not_equals(v.clone()))
                        .with_updates([Update::assign(out, v)]),
                );
            }
            Outcome {
                entry: wrong_loc.into(),
                updates: Vec::new(),
            }
        };
        self.decide(
            from,
            &Expr::Bool(true),
            Vec::new(),
            cases,
            (correct.entry, correct.updates),
            vec![Some(wrong)],
            "correct",
        );
    }

    fn output_type(&self, name: &str) -> VarType {
        self.cx.plps[self.i]
            .params
            .get(name)
            .map(|p| p.ty.clone())
            .or_else(|| self.cx.vars.get(name).map(|(_, _, t)| t.clone()))
            .unwrap_or(VarType::Bool)
    }

    /// Every value of a type, as IR literals (at most 256).
    fn domain(&mut self, ty: &VarType, path: &ModelPath) -> Vec<Expr> {
        let (lo, hi, step) = match ty {
            VarType::Bool => return vec![Expr::Bool(false), Expr::Bool(true)],
            VarType::Int { lo, hi } => (*lo, *hi, 1),
            VarType::Real { lo, hi, resolution } => {
                let e = self.cx.scales.value.ilog10();
                let f = |d: Decimal| {
                    d.scaled_to(e)
                        .and_then(|v| i64::try_from(v).ok())
                        .unwrap_or(0)
                };
                (f(*lo), f(*hi), f(*resolution).max(1))
            }
        };
        let count = (hi - lo) / step + 1;
        if count > 256 {
            self.diags.push(
                Diagnostic::error(
                    Code::ObservationDomain,
                    format!("the observed output has {count} values, too many to enumerate"),
                )
                .at(path.clone())
                .with_help("observe into a variable with at most 256 values, or give a ground truth observed correctly with probability 1"),
            );
            return Vec::new();
        }
        (0..count).map(|k| Expr::Int(lo + k * step)).collect()
    }

    /// `from → end` with the goal, side effects and release; `end` reports done.
    fn finish(
        &mut self,
        from: LocationId,
        end: LocationId,
        updates: &mut Vec<Update>,
        info: &super::PlpInfo,
    ) {
        if !self.plp.side_effects.is_empty() {
            let mut fx = Vec::new();
            let path = self.field("side_effects");
            self.effects(&self.plp.side_effects, None, &path, &mut fx);
            updates.extend(fx);
        }
        updates.extend(self.release.iter().cloned());
        updates.extend(self.give_back.iter().cloned());
        updates.push(set(self.status, status::SUCCEEDED));
        self.b
            .edge(from, end, EdgeSpec::updates(std::mem::take(updates)));
        let (Some(wait), Some(start)) = (self.wait, self.start) else {
            return;
        };
        match &self.plp.repeat {
            None => self
                .b
                .edge(end, wait, EdgeSpec::sync(Sync::send(info.done))),
            Some(r) => {
                let r = self.cond(r, "repeat");
                self.b.edge(end, start, EdgeSpec::guard(r.clone()));
                self.b.edge(
                    end,
                    wait,
                    EdgeSpec::guard(not(r)).with_sync(Sync::send(info.done)),
                );
            }
        }
    }
}

/// An outcome of a probabilistic choice: where it leads, and its updates.
struct Outcome {
    entry: Node,
    updates: Vec<Update>,
}

fn conjuncts<'e>(e: &'e MExpr, out: &mut Vec<&'e MExpr>) {
    match e {
        MExpr::Binary {
            op: BinOp::And,
            lhs,
            rhs,
        } => {
            conjuncts(lhs, out);
            conjuncts(rhs, out);
        }
        other => out.push(other),
    }
}

/// The name of the failure a trap location stands for: `trap_failure_slip`
/// → `slip`, `trap_precondition` → `precondition`, `trap_concurrent_0` →
/// `concurrent_0` (as [`Plp::failure_names`] lists them).
pub(super) fn failure_of_trap(trap: &str) -> &str {
    let rest = trap.strip_prefix("trap_").unwrap_or(trap);
    rest.strip_prefix("failure_").unwrap_or(rest)
}
