//! Tables of valid and invalid queries, and property tests.

use proptest::prelude::*;

use super::*;
use crate::diagnostic::Code;
use crate::expr::{BinOp, Quantifier, UnOp, parse_expr};

fn e(text: &str) -> Expr {
    parse_expr(text).unwrap_or_else(|d| panic!("{text}: {d}"))
}

fn d(text: &str) -> Decimal {
    text.parse().unwrap_or_else(|_| panic!("{text}"))
}

fn pr(bounds: SmcBounds, path: PathFormula) -> ProbabilityQuery {
    ProbabilityQuery { bounds, path }
}

fn time(t: &str) -> SmcBounds {
    SmcBounds::new(Bound::Time(d(t)))
}

#[test]
fn valid_queries_have_the_expected_shape() {
    let cases: Vec<(&str, Query, &str)> = vec![
        (
            "E<> door_crossed",
            Query::possibly(e("door_crossed")),
            "E<> door_crossed",
        ),
        (
            "  E <>   deadlock ",
            Query::possibly(Expr::Deadlock),
            "E<> deadlock",
        ),
        ("E< >x", Query::possibly(e("x")), "E<> x"),
        (
            "A[] !deadlock",
            Query::invariantly(e("!deadlock")),
            "A[] !deadlock",
        ),
        (
            "A [ ] battery>0",
            Query::invariantly(e("battery > 0")),
            "A[] battery > 0",
        ),
        (
            "E[] open_door.running",
            Query::potentially(e("open_door.running")),
            "E[] open_door.running",
        ),
        (
            "A<>door_script.done",
            Query::eventually(e("door_script.done")),
            "A<> door_script.done",
        ),
        (
            "open_door.running-->open_door.succeeded||open_door.failed",
            Query::leads_to(
                e("open_door.running"),
                e("open_door.succeeded || open_door.failed"),
            ),
            "open_door.running --> open_door.succeeded || open_door.failed",
        ),
        (
            "a -> b --> c imply d",
            Query::leads_to(e("a -> b"), e("c -> d")),
            "a imply b --> c imply d",
        ),
        (
            "Pr[<=100](<> door_crossed)",
            Query::Probability(pr(time("100"), PathFormula::Eventually(e("door_crossed")))),
            "Pr[<=100](<> door_crossed)",
        ),
        (
            "Pr [ <= 12.5 ; 300 ] ( [ ] battery > 10 )",
            Query::Probability(pr(
                time("12.5").with_runs(300),
                PathFormula::Always(e("battery > 10")),
            )),
            "Pr[<=12.5; 300]([] battery > 10)",
        ),
        (
            "Pr[t<=10](<>done)",
            Query::Probability(pr(
                SmcBounds::new(Bound::clock("t", 10)),
                PathFormula::Eventually(e("done")),
            )),
            "Pr[t<=10](<> done)",
        ),
        (
            "Pr[#<=0](<> done)",
            Query::Probability(pr(
                SmcBounds::new(Bound::Steps(0)),
                PathFormula::Eventually(e("done")),
            )),
            "Pr[#<=0](<> done)",
        ),
        (
            "Pr[<=100](<> door_crossed) >= 0.9",
            pr(time("100"), PathFormula::Eventually(e("door_crossed"))).at_least(d("0.9")),
            "Pr[<=100](<> door_crossed) >= 0.9",
        ),
        (
            "Pr[<=100](<> door_crossed)>=1",
            pr(time("100"), PathFormula::Eventually(e("door_crossed"))).at_least(d("1")),
            "Pr[<=100](<> door_crossed) >= 1.0",
        ),
        (
            "Pr[#<=5; 10]([] ok) <= 0",
            pr(
                SmcBounds::new(Bound::Steps(5)).with_runs(10),
                PathFormula::Always(e("ok")),
            )
            .at_most(d("0")),
            "Pr[#<=5; 10]([] ok) <= 0.0",
        ),
        (
            "Pr[<=10](<> a) >= Pr[<=20](<> b)",
            Query::Comparison(ComparisonQuery {
                left: pr(time("10"), PathFormula::Eventually(e("a"))),
                relation: Relation::AtLeast,
                right: pr(time("20"), PathFormula::Eventually(e("b"))),
            }),
            "Pr[<=10](<> a) >= Pr[<=20](<> b)",
        ),
        (
            "E[<=100; 500](max: battery)",
            Query::Expectation(ExpectationQuery {
                bounds: time("100").with_runs(500),
                aggregate: Aggregate::Max,
                expr: e("battery"),
            }),
            "E[<=100; 500](max: battery)",
        ),
        (
            "E [<=1e2] ( min : a + b )",
            Query::Expectation(ExpectationQuery {
                bounds: time("100"),
                aggregate: Aggregate::Min,
                expr: e("a + b"),
            }),
            "E[<=100](min: a + b)",
        ),
        (
            "simulate [<=100; 10] { x, y + 1 }",
            Query::Simulate(SimulateQuery {
                bounds: time("100").with_runs(10),
                exprs: vec![e("x"), e("y + 1")],
                filter: None,
            }),
            "simulate [<=100; 10] {x, y + 1}",
        ),
        (
            "simulate[<=100]{x}:door_open",
            Query::Simulate(SimulateQuery {
                bounds: time("100"),
                exprs: vec![e("x")],
                filter: Some(SimulateFilter {
                    limit: None,
                    predicate: e("door_open"),
                }),
            }),
            "simulate [<=100] {x} : door_open",
        ),
        (
            "simulate [#<=50; 20] {x} : 3 : x > 2",
            Query::Simulate(SimulateQuery {
                bounds: SmcBounds::new(Bound::Steps(50)).with_runs(20),
                exprs: vec![e("x")],
                filter: Some(SimulateFilter {
                    limit: Some(3),
                    predicate: e("x > 2"),
                }),
            }),
            "simulate [#<=50; 20] {x} : 3 : x > 2",
        ),
        (
            "simulate [<=1] {x} : 3",
            Query::Simulate(SimulateQuery {
                bounds: time("1"),
                exprs: vec![e("x")],
                filter: Some(SimulateFilter {
                    limit: None,
                    predicate: e("3"),
                }),
            }),
            "simulate [<=1] {x} : 3",
        ),
        (
            "E<> exists (i : int[0, 2]) i == x",
            Query::possibly(e("exists (i : 0..=2) i == x")),
            "E<> exists (i : int[0,2]) i == x",
        ),
        ("E --> F", Query::leads_to(e("E"), e("F")), "E --> F"),
    ];
    for (text, expected, printed) in cases {
        let q = parse_query(text).unwrap_or_else(|d| panic!("{text}: {d}"));
        assert_eq!(q, expected, "{text}");
        assert_eq!(q.to_string(), printed, "{text}");
        assert_eq!(parse_query(printed), Ok(q.clone()), "{printed}");
        let json = serde_json::to_string(&q).expect("serialises");
        let back: Query = serde_json::from_str(&json).expect("deserialises");
        assert_eq!(back, q, "{json}");
    }
}

#[test]
fn invalid_queries_are_located() {
    let cases: &[(&str, Code, usize, &str)] = &[
        ("Pr[<=100](<> p", Code::QuerySyntax, 15, "close the `(`"),
        ("X<> p", Code::QuerySyntax, 1, "quantifiers"),
        ("e<> p", Code::QuerySyntax, 1, "upper case"),
        ("B[] p", Code::QuerySyntax, 1, "quantifiers"),
        ("Pr[<=100](<> deadlock)", Code::MisplacedDeadlock, 14, "E<>"),
        ("E[] !deadlock", Code::MisplacedDeadlock, 6, "E<>"),
        ("a && deadlock --> b", Code::MisplacedDeadlock, 6, "E<>"),
        (
            "simulate [<=1] {x} : deadlock",
            Code::MisplacedDeadlock,
            22,
            "E<>",
        ),
        (
            "Pr[<=100](<> p) >= 1.5",
            Code::InvalidQueryBound,
            20,
            "[0, 1]",
        ),
        (
            "Pr[<=100](<> p) <= -0.5",
            Code::InvalidQueryBound,
            20,
            "[0, 1]",
        ),
        ("Pr[<=-5](<> p)", Code::InvalidQueryBound, 6, "non-negative"),
        (
            "Pr[<=10; 0](<> p)",
            Code::InvalidQueryBound,
            10,
            "at least 1",
        ),
        (
            "Pr[<=10; 2.5](<> p)",
            Code::InvalidQueryBound,
            10,
            "at least 1",
        ),
        (
            "simulate 10 [<=100] {x}",
            Code::QuerySyntax,
            10,
            "simulate [<=100; 10] {x}",
        ),
        ("Pr[<=100] <> p", Code::QuerySyntax, 11, "Pr[<=100](<> p)"),
        ("E<> p q", Code::QuerySyntax, 7, "one query per line"),
        ("", Code::QuerySyntax, 1, "E<>"),
        ("   ", Code::QuerySyntax, 4, "E<>"),
        ("E<>", Code::QuerySyntax, 4, "E<> deadlock"),
        ("A[]]", Code::QuerySyntax, 4, "A[] !deadlock"),
        ("p -->", Code::QuerySyntax, 6, "-->"),
        ("E[<=10; 5](avg: x)", Code::QuerySyntax, 12, "`max`"),
        (
            "Pr[#<=-1](<> p)",
            Code::InvalidQueryBound,
            7,
            "whole number",
        ),
        (
            "Pr[#<=1.5](<> p)",
            Code::InvalidQueryBound,
            7,
            "whole number",
        ),
        ("Pr[<=10](<> p) > 0.5", Code::QuerySyntax, 16, "`>=`"),
        ("Pr[<=10](<> p) >= theta", Code::QuerySyntax, 19, "literal"),
        ("Pr[<=10](<> p) ?", Code::QuerySyntax, 16, "old"),
        ("Pr[<10](<> p)", Code::QuerySyntax, 4, "<="),
        ("Pr[100](<> p)", Code::QuerySyntax, 4, "[<=100]"),
        ("Pr[<=10, 5](<> p)", Code::QuerySyntax, 8, ";"),
        ("Pr[<=10](p)", Code::QuerySyntax, 10, "(<> p)"),
        ("Pr(<> p)", Code::QuerySyntax, 3, "bound"),
        (
            "E[<=10; 5](<> p)",
            Code::QuerySyntax,
            12,
            "Pr[<=10; 5](<> p)",
        ),
        ("door_open", Code::QuerySyntax, 1, "E<> door_open"),
        ("A<> (a && b", Code::QuerySyntax, 12, "expected `)`"),
        ("A p", Code::QuerySyntax, 3, "A[] p"),
        ("AG p", Code::QuerySyntax, 1, "A[] p"),
        ("<> p", Code::QuerySyntax, 1, "E<> p"),
        ("simulate [<=10] {}", Code::QuerySyntax, 18, "at least one"),
        ("simulate [<=10] {x y}", Code::QuerySyntax, 20, "`,`"),
        (
            "simulate [<=10] {x} : 0 : p",
            Code::InvalidQueryBound,
            23,
            "at least 1",
        ),
        ("sup: x", Code::QuerySyntax, 1, "E[<=T; N](max: e)"),
        ("E<> a = 1", Code::QuerySyntax, 7, "=="),
        ("E<> a $ b", Code::QuerySyntax, 7, "operators"),
        ("Pr[<=10](<> p U q)", Code::QuerySyntax, 15, "until"),
        ("Pr[<=1e40](<> p)", Code::InvalidNumber, 6, "exact"),
    ];
    for (text, code, column, hint) in cases {
        let err = match parse_query(text) {
            Ok(q) => panic!("{text:?} parsed as {q:?}"),
            Err(err) => err,
        };
        assert_eq!(err.code, *code, "{text:?}: {err}");
        assert_eq!(err.column(), Some(*column), "{text:?}: {err}");
        let help = err.help.clone().unwrap_or_default();
        assert!(
            help.contains(hint) || err.message.contains(hint),
            "{text:?}: hint {hint:?} missing from\n{err}"
        );
        // Rendering never panics and shows the caret line.
        assert!(err.to_string().contains('^'), "{err}");
    }
}

#[test]
fn docs_example_hypothesis() {
    let q: Query = "Pr[<=100](<> door_crossed) >= 0.9".parse().expect("parses");
    assert!(q.is_statistical());
    assert_eq!(q.kind_name(), "hypothesis");
    assert_eq!(q.predicates(), vec![&Expr::var("door_crossed")]);
    assert_eq!(q.to_string(), "Pr[<=100](<> door_crossed) >= 0.9");
}

#[test]
fn kind_names_and_predicates() {
    for (text, kind, symbolic, preds) in [
        ("E<> a", "E<>", true, 1),
        ("A[] a", "A[]", true, 1),
        ("E[] a", "E[]", true, 1),
        ("A<> a", "A<>", true, 1),
        ("a --> b", "-->", true, 2),
        ("Pr[<=1](<> a)", "probability", false, 1),
        ("Pr[<=1](<> a) >= 0.5", "hypothesis", false, 1),
        ("Pr[<=1](<> a) <= Pr[<=1]([] b)", "comparison", false, 2),
        ("E[<=1; 2](min: a)", "expectation", false, 1),
        ("simulate [<=1] {a, b} : c", "simulate", false, 3),
    ] {
        let q = parse_query(text).expect(text);
        assert_eq!(q.kind_name(), kind);
        assert_eq!(q.is_symbolic(), symbolic);
        assert_eq!(q.is_statistical(), !symbolic);
        assert_eq!(q.predicates().len(), preds, "{text}");
    }
}

#[test]
fn scaled_time_multiplies_time_and_clock_bounds() {
    let q = parse_query("Pr[<=2.5; 10](<> a) >= Pr[t<=0.25](<> b)").expect("parses");
    let s = q.scaled_time(100).expect("exact");
    assert_eq!(s.to_string(), "Pr[<=250; 10](<> a) >= Pr[t<=25](<> b)");
    let err = q.scaled_time(10).expect_err("0.25 is 2.5 ticks");
    assert_eq!(err.code, Code::InvalidQueryBound);
    assert!(err.message.contains("2.5 ticks"), "{}", err.message);
    assert_eq!(
        q.scaled_time(0).map_err(|d| d.code),
        Err(Code::InvalidQueryBound)
    );

    let steps = parse_query("simulate [#<=7; 3] {x}").expect("parses");
    assert_eq!(steps.scaled_time(1000), Ok(steps.clone()));
    let symbolic = parse_query("A[] x <= 2.5").expect("parses");
    assert_eq!(symbolic.scaled_time(3), Ok(symbolic.clone()));
    let e = parse_query("E[<=1](max: x)").expect("parses");
    assert_eq!(
        e.scaled_time(u64::MAX).expect("fits").to_string(),
        format!("E[<={}](max: x)", u64::MAX)
    );
}

#[test]
fn mapping_and_lowering() {
    let q = parse_query("simulate [<=1] {a, b} : 2 : a in 1..3").expect("parses");
    let renamed = q.map_predicates(|e| e.substitute(&|n| Some(Expr::var(format!("g_{n}")))));
    assert_eq!(
        renamed.to_string(),
        "simulate [<=1] {g_a, g_b} : 2 : g_a in 1..3"
    );
    assert_eq!(
        q.lower_ranges().to_string(),
        "simulate [<=1] {a, b} : 2 : 1 <= a && a < 3"
    );
    let failed: Result<Query, &str> = q.try_map_predicates(|_| Err("no"));
    assert_eq!(failed, Err("no"));
    let nested = parse_query("E<> !(x in 0..=2) || y").expect("parses");
    assert_eq!(
        nested.lower_ranges().to_string(),
        "E<> !(0 <= x && x <= 2) || y"
    );
}

// ── property tests ──────────────────────────────────────────────────────

fn arb_name() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("a"),
        Just("b"),
        Just("door_open"),
        Just("open_door.succeeded"),
        Just("cross.done"),
    ]
    .prop_map(String::from)
}

fn arb_decimal(max_int: i64) -> impl Strategy<Value = Decimal> {
    (0..max_int, 0u32..4).prop_map(|(m, s)| Decimal::new(m.into(), s).unwrap_or(Decimal::ZERO))
}

/// Random expressions without `deadlock`; `deadlock` is mixed in separately.
fn arb_expr(deadlock: bool) -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        any::<bool>().prop_map(Expr::Bool),
        (-1000i64..1000, 0u32..3)
            .prop_map(|(m, s)| Expr::Num(Decimal::new(m.into(), s).unwrap_or(Decimal::ZERO))),
        arb_name().prop_map(Expr::Var),
        if deadlock {
            Just(Expr::Deadlock).boxed()
        } else {
            Just(Expr::var("b")).boxed()
        },
    ];
    leaf.prop_recursive(4, 32, 3, |inner| {
        prop_oneof![
            (inner.clone(), any::<bool>()).prop_map(|(e, neg)| Expr::Unary {
                op: if neg { UnOp::Neg } else { UnOp::Not },
                expr: Box::new(e)
            }),
            (
                inner.clone(),
                inner.clone(),
                prop_oneof![
                    Just(BinOp::Add),
                    Just(BinOp::Sub),
                    Just(BinOp::Mul),
                    Just(BinOp::Rem),
                    Just(BinOp::Lt),
                    Just(BinOp::Le),
                    Just(BinOp::Ge),
                    Just(BinOp::Eq),
                    Just(BinOp::Ne),
                    Just(BinOp::And),
                    Just(BinOp::Or),
                    Just(BinOp::Imply),
                ]
            )
                .prop_map(|(l, r, op)| Expr::binary(op, l, r)),
            (inner.clone(), inner.clone(), inner.clone(), any::<bool>()).prop_map(
                |(e, lo, hi, inclusive)| Expr::InRange {
                    expr: Box::new(e),
                    lo: Box::new(lo),
                    hi: Box::new(hi),
                    inclusive
                }
            ),
            (inner.clone(), inner.clone(), inner, any::<bool>()).prop_map(|(lo, hi, body, all)| {
                Expr::Quant {
                    kind: if all {
                        Quantifier::Forall
                    } else {
                        Quantifier::Exists
                    },
                    var: "i".into(),
                    lo: Box::new(lo),
                    hi: Box::new(hi),
                    body: Box::new(body),
                }
            }),
        ]
    })
}

fn arb_bounds() -> impl Strategy<Value = SmcBounds> {
    let bound = prop_oneof![
        arb_decimal(100_000).prop_map(Bound::Time),
        (arb_name(), arb_decimal(1000)).prop_map(|(clock, limit)| Bound::Clock { clock, limit }),
        (0u64..1_000_000).prop_map(Bound::Steps),
    ];
    (bound, proptest::option::of(1u64..100_000)).prop_map(|(bound, runs)| SmcBounds { bound, runs })
}

fn arb_probability() -> impl Strategy<Value = ProbabilityQuery> {
    (arb_bounds(), arb_expr(false), any::<bool>()).prop_map(|(bounds, p, eventually)| {
        ProbabilityQuery {
            bounds,
            path: if eventually {
                PathFormula::Eventually(p)
            } else {
                PathFormula::Always(p)
            },
        }
    })
}

fn arb_relation() -> impl Strategy<Value = Relation> {
    prop_oneof![Just(Relation::AtLeast), Just(Relation::AtMost)]
}

fn arb_query() -> impl Strategy<Value = Query> {
    prop_oneof![
        arb_expr(true).prop_map(Query::possibly),
        arb_expr(true).prop_map(Query::invariantly),
        arb_expr(false).prop_map(Query::potentially),
        arb_expr(false).prop_map(Query::eventually),
        (arb_expr(false), arb_expr(false)).prop_map(|(p, q)| Query::leads_to(p, q)),
        arb_probability().prop_map(Query::Probability),
        (arb_probability(), arb_relation(), 0i128..=1000).prop_map(|(probability, relation, t)| {
            Query::Hypothesis(HypothesisQuery {
                probability,
                relation,
                threshold: Decimal::new(t, 3).unwrap_or(Decimal::ZERO),
            })
        }),
        (arb_probability(), arb_relation(), arb_probability()).prop_map(
            |(left, relation, right)| Query::Comparison(ComparisonQuery {
                left,
                relation,
                right
            })
        ),
        (arb_bounds(), any::<bool>(), arb_expr(false)).prop_map(|(bounds, max, expr)| {
            Query::Expectation(ExpectationQuery {
                bounds,
                aggregate: if max { Aggregate::Max } else { Aggregate::Min },
                expr,
            })
        }),
        (
            arb_bounds(),
            proptest::collection::vec(arb_expr(false), 1..4),
            proptest::option::of((proptest::option::of(1u64..50), arb_expr(false)))
        )
            .prop_map(|(bounds, exprs, filter)| Query::Simulate(SimulateQuery {
                bounds,
                exprs,
                filter: filter.map(|(limit, predicate)| SimulateFilter { limit, predicate }),
            })),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn print_then_parse_round_trips(q in arb_query()) {
        let text = q.to_string();
        prop_assert!(!text.contains('\n'));
        let back = parse_query(&text).map_err(|d| TestCaseError::fail(format!("{text}\n{d}")))?;
        prop_assert_eq!(&back, &q, "{}", text);
        let lowered = q.lower_ranges().to_string();
        prop_assert!(!lowered.contains(" in "), "{}", lowered);
        prop_assert!(parse_query(&lowered).is_ok(), "{}", lowered);
    }

    #[test]
    fn arbitrary_text_never_panics(s in "\\PC{0,80}") {
        let _ = parse_query(&s);
        let _ = parse_queries(&s);
    }

    #[test]
    fn query_soup_never_panics(
        s in "(E|A|Pr|simulate|max|min|deadlock|p|0\\.5|1|-|#|<=|>=|<>|\\[\\]|\\[|\\]|\\(|\\)|\\{|\\}|;|:|,|-->| |\\\\\n|//|/\\*|\\*/|\n){0,30}"
    ) {
        if let Ok(q) = parse_query(&s) {
            let text = q.to_string();
            prop_assert_eq!(parse_query(&text), Ok(q.clone()), "{} -> {}", s, text);
            let _ = q.scaled_time(3);
            let _ = q.check_names(&|_| false, &["p", "deadlock"]);
        }
        let _ = parse_queries(&s);
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let at_limit = format!("E<> {}a{}", "(".repeat(63), ")".repeat(63));
    let q = parse_query(&at_limit).expect("63 levels are fine");
    assert_eq!(parse_query(&q.to_string()), Ok(q));
    let mixed = format!(
        "A[] {}{}a{}",
        "!(".repeat(20),
        "-".repeat(20),
        ")".repeat(20)
    );
    assert!(parse_query(&mixed).is_ok(), "{mixed}");
    for text in [
        format!("E<> {}a{}", "(".repeat(100_000), ")".repeat(100_000)),
        format!("E<> {}a", "!".repeat(100_000)),
        format!("E<> a{}", " -> a".repeat(100_000)),
        format!("Pr[<=1](<> {}a)", "forall (i : 0..=1) ".repeat(100)),
        format!("E<> a{}", " && b".repeat(600)),
        format!("E<> a{}", " && b".repeat(100_000)),
    ] {
        let err = parse_query(&text).expect_err("too deep");
        assert_eq!(err.code, Code::QuerySyntax);
        assert!(
            err.message.contains("nests") || err.message.contains("tokens"),
            "{}",
            err.message
        );
    }
    // A long flat chain is fine up to the depth limit.
    let flat = format!("E<> a{}", " - b && c".repeat(200));
    let q = parse_query(&flat).expect("400 deep");
    assert_eq!(parse_query(&q.to_string()), Ok(q));
}
