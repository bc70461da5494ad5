//! The typeable syntax of constraints and `L_KB` formulas (`docs/algorithm.md`,
//! "Conditional Doxastic Logic on Knowledge Bases"): printing then parsing gives the same
//! AST, parse errors carry the character position of the problem, garbage
//! never panics, and `in(c)` is by name or by syntactic identity.

mod common;

use common::{breakfast, random_expr, random_formula, random_vocabulary};
use epike::error::ParseError;
use epike::logic::{
    parse_constraint, parse_formula, ConstraintId, ConstraintKind, Expr, Formula, Language, Vocabulary,
    MAX_FORMULA_DEPTH, MAX_TEXT_LEN,
};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn parse_err(lang: &mut Language, text: &str) -> ParseError {
    match parse_formula(text, lang) {
        Ok(f) => panic!("{text:?} parsed as {}", f.display(lang)),
        Err(e) => e,
    }
}

fn assert_error_at(lang: &mut Language, text: &str, position: usize) {
    let e = parse_err(lang, text);
    assert_eq!(e.position, position, "{text:?}: {e}\n{}", e.caret());
    assert_eq!(e.source, text);
}

// ---------------------------------------------------------------------------
// Round trips.

#[test]
fn constraint_round_trip_on_random_constraints() {
    let mut rng = StdRng::seed_from_u64(0x51_0001);
    for _ in 0..1000 {
        let voc = random_vocabulary(&mut rng);
        let depth = rng.random_range(1..=6);
        let e = random_expr(&mut rng, &voc, depth, true);
        let text = e.display(&voc).to_string();
        let back = parse_constraint(&text, &voc).unwrap_or_else(|err| panic!("{text:?}: {err}"));
        assert_eq!(back, e, "{text}");
    }
}

/// A language over a random vocabulary with named and unnamed constraints.
fn random_language(rng: &mut StdRng) -> (Language, Vec<ConstraintId>) {
    let voc = random_vocabulary(rng);
    let mut lang = Language::new(voc, &["R", "H", "agent_3"]).unwrap();
    let mut pool = Vec::new();
    for i in 0..6 {
        let e = random_expr(rng, lang.vocabulary(), 3, false);
        if i % 2 == 0 && lang.find(&e).is_none_or(|c| lang.constraint(c).name.is_none()) {
            match lang.add_named(&format!("C{i}"), &e, None, ConstraintKind::Task) {
                Ok(c) => pool.push(c),
                Err(err) => panic!("add_named: {err}"),
            }
        } else {
            pool.push(lang.intern(&e, ConstraintKind::Query).unwrap());
        }
    }
    (lang, pool)
}

#[test]
fn formula_round_trip_on_random_formulas() {
    let mut rng = StdRng::seed_from_u64(0x51_0002);
    for _ in 0..1000 {
        let (mut lang, pool) = random_language(&mut rng);
        let depth = rng.random_range(1..=6);
        let f = random_formula(&mut rng, &pool, 3, depth);
        let text = f.display(&lang).to_string();
        let back = parse_formula(&text, &mut lang).unwrap_or_else(|err| panic!("{text:?}: {err}"));
        assert_eq!(back, f, "{text}");
        // Printing the parsed formula gives the same text.
        assert_eq!(back.display(&lang).to_string(), text);
    }
}

#[test]
fn paper_style_formulas_parse_with_documented_precedence() {
    let mut b = breakfast();
    let lang = &mut b.lang;
    let c1 = Formula::In(b.c1);
    let (r, h) = (b.r, b.h);
    let f = parse_formula("B[R] in(C1) & suc", lang).unwrap();
    assert_eq!(f, Formula::And(vec![c1.clone().believed_by(r), Formula::Suc]));
    let f = parse_formula("!in(C1) | suc", lang).unwrap();
    assert_eq!(f, Formula::Or(vec![c1.clone().not(), Formula::Suc]));
    let f = parse_formula("in(C1) -> suc -> true", lang).unwrap();
    let expected = Formula::Implies(
        Box::new(c1.clone()),
        Box::new(Formula::Implies(Box::new(Formula::Suc), Box::new(Formula::True))),
    );
    assert_eq!(f, expected);
    let f = parse_formula("B[H | in(C1)] in(C1)", lang).unwrap();
    assert_eq!(f, Formula::Believes { agent: h, condition: Some(Box::new(c1.clone())), body: Box::new(c1.clone()) });
    let f = parse_formula("B[R] B[H] sat(container=mug & drink=juice)", lang).unwrap();
    let mj = lang.find(&Expr::And(vec![Expr::Assign(b.container, 0), Expr::Assign(b.drink, 1)])).unwrap();
    assert_eq!(f, Formula::Sat(mj).believed_by(h).believed_by(r));
    // The shorthand `mug` and Unicode connectives denote the same formula.
    assert_eq!(parse_formula("¬B[R] sat(mug ∧ juice) ∨ suc", lang).unwrap(), {
        Formula::Or(vec![Formula::Sat(mj).believed_by(r).not(), Formula::Suc])
    });
    let f = parse_formula("entailed(false)", lang).unwrap();
    assert_eq!(f, Formula::Entailed(lang.find(&Expr::False).unwrap()));
    assert_eq!(parse_formula("  suc  ", lang).unwrap(), Formula::Suc);
}

// ---------------------------------------------------------------------------
// Parse errors and their positions.

#[test]
fn unknown_agent_error_points_at_the_agent() {
    let mut b = breakfast();
    assert_error_at(&mut b.lang, "B[X] in(C1)", 2);
    assert_error_at(&mut b.lang, "B[R | B[Y] suc] suc", 8);
    assert_error_at(&mut b.lang, "in(C1) & B[ nobody ] suc", 12);
    // Positions count characters, not bytes.
    assert_error_at(&mut b.lang, "¬¬B[X] in(C1)", 4);
}

#[test]
fn unknown_value_error_points_at_the_value() {
    let mut b = breakfast();
    assert_error_at(&mut b.lang, "in(container=cup)", 13);
    assert_error_at(&mut b.lang, "sat(drink = tea)", 12);
    assert_error_at(&mut b.lang, "∧∧", 0);
    let voc = b.lang.vocabulary().clone();
    let e = parse_constraint("mug & container=cup", &voc).unwrap_err();
    assert_eq!(e.position, 16);
    // An unknown variable is reported at the variable, an unknown bare name at the name.
    assert_error_at(&mut b.lang, "in(cup=mug)", 3);
    assert_error_at(&mut b.lang, "in(mug & tea)", 9);
}

#[test]
fn ambiguous_value_shorthand_is_an_error_at_the_value() {
    let mut voc = Vocabulary::new();
    voc.add_variable("left", &["x", "y"]).unwrap();
    voc.add_variable("right", &["x", "z"]).unwrap();
    let mut lang = Language::new(voc, &["R"]).unwrap();
    assert_error_at(&mut lang, "in(y & x)", 7);
    assert!(parse_formula("in(y & left=x & z)", &mut lang).is_ok());
}

#[test]
fn trailing_garbage_error_points_at_the_garbage() {
    let mut b = breakfast();
    assert_error_at(&mut b.lang, "in(C1) in(C1)", 7);
    assert_error_at(&mut b.lang, "suc suc", 4);
    assert_error_at(&mut b.lang, "in(C1) # suc", 7);
    assert_error_at(&mut b.lang, "in(C1) - suc", 7);
    assert_error_at(&mut b.lang, "in(C1) <- suc", 7);
    assert_error_at(&mut b.lang, "in(C1) & bogus", 9);
    assert_error_at(&mut b.lang, "in(C1) <-> suc <-> suc", 15);
    let voc = b.lang.vocabulary().clone();
    assert_eq!(parse_constraint("mug coffee", &voc).unwrap_err().position, 4);
}

#[test]
fn unbalanced_parentheses_error_positions() {
    let mut b = breakfast();
    assert_error_at(&mut b.lang, "(in(C1)", 7);
    assert_error_at(&mut b.lang, "in(C1))", 6);
    assert_error_at(&mut b.lang, "in(mug", 6);
    assert_error_at(&mut b.lang, "((suc) & (in(C1)", 16);
    assert_error_at(&mut b.lang, "in(mug & (coffee | juice)", 25);
    assert_error_at(&mut b.lang, ")", 0);
    assert_error_at(&mut b.lang, "B[R", 3);
    assert_error_at(&mut b.lang, "B[R] ", 5);
    assert_error_at(&mut b.lang, "in()", 3);
    assert_error_at(&mut b.lang, "", 0);
}

#[test]
fn unclosed_in_after_constraint_name_points_at_the_missing_parenthesis() {
    // `C1` is a known constraint name; what is wrong is the missing `)`.
    let mut b = breakfast();
    assert_error_at(&mut b.lang, "in(C1", 5);
    assert_error_at(&mut b.lang, "B[R] in(C1 & suc", 11);
}

#[test]
fn nesting_depth_limit_is_enforced_at_the_first_too_deep_subformula() {
    let mut b = breakfast();
    let n = MAX_FORMULA_DEPTH;
    // n - 1 negations over an atom: depth n, accepted.
    let ok = format!("{}in(C1)", "!".repeat(n - 1));
    let f = parse_formula(&ok, &mut b.lang).unwrap();
    assert_eq!(f.depth(), n);
    // One more is refused with a message that names the limit.
    let e = parse_err(&mut b.lang, &format!("{}in(C1)", "!".repeat(n)));
    assert!(e.message.contains(&format!("deeper than {n}")), "{e}");
    // Beliefs nest too: the body of the n-th `B[R] ` starts at 5n.
    let ok = format!("{}suc", "B[R] ".repeat(n - 1));
    assert_eq!(parse_formula(&ok, &mut b.lang).unwrap().depth(), n);
    let e = parse_err(&mut b.lang, &format!("{}suc", "B[R] ".repeat(n)));
    assert!(e.message.contains(&format!("deeper than {n}")), "{e}");
    // Very deep input is refused, not a stack overflow.
    let deep = format!("{}suc{}", "(".repeat(5000), ")".repeat(5000));
    assert!(parse_formula(&deep, &mut b.lang).is_err());
    let deep = "!".repeat(MAX_TEXT_LEN - 3) + "mug";
    assert!(parse_constraint(&deep, b.lang.vocabulary()).is_err());
    // Constraints have the same limit.
    let voc = b.lang.vocabulary().clone();
    assert!(parse_constraint(&format!("{}mug", "!".repeat(n - 1)), &voc).is_ok());
    let e = parse_constraint(&format!("{}mug", "!".repeat(n)), &voc).unwrap_err();
    assert!(e.message.contains(&format!("deeper than {n}")), "{e}");
}

#[test]
fn overlong_text_is_refused() {
    let mut b = breakfast();
    let long = "suc & ".repeat(MAX_TEXT_LEN / 6 + 1) + "suc";
    assert!(long.chars().count() > MAX_TEXT_LEN);
    let e = parse_err(&mut b.lang, &long);
    assert!(e.position <= long.chars().count());
    // Just under the limit is fine.
    let fits = "suc & ".repeat((MAX_TEXT_LEN - 3) / 6) + "suc";
    assert!(fits.chars().count() <= MAX_TEXT_LEN);
    assert!(parse_formula(&fits, &mut b.lang).is_ok());
}

// ---------------------------------------------------------------------------
// Garbage never panics; what parses round-trips.

const TOKENS: &[&str] = &[
    "B",
    "[",
    "]",
    "(",
    ")",
    "!",
    "&",
    "|",
    "->",
    "<->",
    "<-",
    "-",
    "<",
    ">",
    "=",
    "in",
    "entailed",
    "sat",
    "suc",
    "true",
    "false",
    "C1",
    "R",
    "H",
    "X",
    "mug",
    "glass",
    "container",
    "coffee",
    "drink",
    "e_mug",
    "cup",
    " ",
    " ",
    "¬",
    "∧",
    "∨",
    "é",
    "#",
    "\n",
    "0",
    "1x",
];

fn check_garbage(lang: &mut Language, text: &str) {
    let len = text.chars().count();
    match parse_formula(text, lang) {
        Ok(f) => {
            let printed = f.display(lang).to_string();
            let back = parse_formula(&printed, lang).unwrap_or_else(|e| panic!("{text:?} -> {printed:?}: {e}"));
            assert_eq!(back, f, "{text:?} -> {printed:?}");
        }
        Err(e) => {
            assert!(e.position <= len, "{text:?}: position {} past the end", e.position);
            assert_eq!(e.source, text);
            let _ = e.caret();
        }
    }
    let voc = lang.vocabulary().clone();
    match parse_constraint(text, &voc) {
        Ok(c) => {
            let printed = c.display(&voc).to_string();
            assert_eq!(parse_constraint(&printed, &voc).unwrap(), c, "{text:?} -> {printed:?}");
        }
        Err(e) => assert!(e.position <= len, "{text:?}: position {} past the end", e.position),
    }
}

#[test]
fn random_token_strings_never_panic() {
    let mut rng = StdRng::seed_from_u64(0x51_0003);
    let mut b = breakfast();
    let mut parsed = 0;
    for _ in 0..5000 {
        let n = rng.random_range(0..24);
        let text: String = (0..n).map(|_| TOKENS[rng.random_range(0..TOKENS.len())]).collect();
        check_garbage(&mut b.lang, &text);
        parsed += usize::from(parse_formula(&text, &mut b.lang).is_ok());
    }
    // Mutations of valid formulas: delete, duplicate or swap a character.
    let seeds = [
        "B[R] B[H] !in((mug & coffee) | (glass & juice))",
        "B[H | in(C1)] in(C1) -> !entailed(false) <-> suc",
        "!B[R] entailed(container=mug & drink=coffee) & sat(e_mug -> mug)",
    ];
    for _ in 0..3000 {
        let mut chars: Vec<char> = seeds[rng.random_range(0..seeds.len())].chars().collect();
        for _ in 0..rng.random_range(1..=3) {
            let i = rng.random_range(0..chars.len());
            match rng.random_range(0..3) {
                0 => {
                    chars.remove(i);
                }
                1 => {
                    let c = chars[i];
                    chars.insert(i, c)
                }
                _ => {
                    let j = rng.random_range(0..chars.len());
                    chars.swap(i, j)
                }
            }
            if chars.is_empty() {
                break;
            }
        }
        let text: String = chars.into_iter().collect();
        check_garbage(&mut b.lang, &text);
        parsed += usize::from(parse_formula(&text, &mut b.lang).is_ok());
    }
    assert!(parsed > 0, "some random strings should parse");
}

#[test]
fn random_bytes_never_panic() {
    let mut rng = StdRng::seed_from_u64(0x51_0004);
    let mut b = breakfast();
    for _ in 0..2000 {
        let n = rng.random_range(0..40);
        let bytes: Vec<u8> = (0..n).map(|_| rng.random_range(0..=255u8)).collect();
        let text = String::from_utf8_lossy(&bytes).into_owned();
        check_garbage(&mut b.lang, &text);
    }
}

// ---------------------------------------------------------------------------
// in(c): by name or by syntactic identity.

#[test]
fn in_by_syntactic_identity_denotes_the_named_constraint() {
    let mut b = breakfast();
    let c1 = b.c1;
    for text in [
        "in(C1)",
        "in((coffee & mug) | (juice & glass))",
        "in((container=mug & drink=coffee) | (container=glass & drink=juice))",
        "in(glass & juice | mug & coffee)",
        "in(((juice & glass)) | (coffee & mug & mug))",
        "in(!!((mug & coffee) | (glass & juice)))",
    ] {
        assert_eq!(parse_formula(text, &mut b.lang).unwrap(), Formula::In(c1), "{text}");
    }
    // It prints by name.
    assert_eq!(Formula::In(c1).display(&b.lang).to_string(), "in(C1)");
    // Equivalent but not syntactically identical: a different constraint.
    for text in ["in(!(!(mug & coffee) & !(glass & juice)))", "in((mug & coffee) | (glass & juice) | false)"] {
        assert_ne!(parse_formula(text, &mut b.lang).unwrap(), Formula::In(c1), "{text}");
    }
    let imp = parse_formula("in(e_mug -> mug)", &mut b.lang).unwrap();
    let disj = parse_formula("in(!e_mug | mug)", &mut b.lang).unwrap();
    assert_ne!(imp, disj);
    // The guard written out is the guard constraint.
    assert_eq!(imp, Formula::In(b.guards[0]));
}

#[test]
fn in_by_identity_holds_in_a_world_holding_the_named_constraint() {
    let mut b = breakfast();
    let mut r = epike::kb::Reasoner::new(&b.lang);
    let kbs = vec![b.kb_with(&mut r, &[b.c1]), b.kb_with(&mut r, &[])];
    let s = common::state(kbs, &[vec![vec![vec![0]], vec![vec![1]]], vec![vec![vec![0]], vec![vec![1]]]], vec![0]);
    assert!(common::sat(&s, &mut b.lang, &mut r, "in((coffee & mug) | (juice & glass))"));
    let s2 = s.pointed_at(vec![1]).unwrap();
    assert!(common::sat(&s2, &mut b.lang, &mut r, "!in((coffee & mug) | (juice & glass))"));
}

#[test]
fn names_are_checked() {
    let mut b = breakfast();
    let e = Expr::True;
    assert!(b.lang.add_named("C1", &Expr::False, None, ConstraintKind::Task).is_err(), "duplicate name");
    assert!(b.lang.add_named("e_mug", &e, None, ConstraintKind::Task).is_err(), "a time point's name");
    assert!(b.lang.add_named("R", &e, None, ConstraintKind::Task).is_err(), "an agent's name");
    assert!(b.lang.add_named("in", &e, None, ConstraintKind::Task).is_err(), "a keyword");
    assert!(b.lang.add_named("1st", &e, None, ConstraintKind::Task).is_err(), "not an identifier");
    let c1_expr = b.lang.constraint(b.c1).expr.clone();
    assert!(b.lang.add_named("Other", &c1_expr, None, ConstraintKind::Task).is_err(), "already named C1");
    assert!(Language::new(Vocabulary::new(), &["B"]).is_err());
    assert!(Language::new(Vocabulary::new(), &["R", "R"]).is_err());
}

#[test]
fn round_trip_holds_up_to_the_depth_limit() {
    // Formulas and constraints whose depth is within MAX_FORMULA_DEPTH print
    // to text that parses back (`docs/formats.md`, "Formula syntax": the depth limit).
    let mut b = breakfast();
    let n = MAX_FORMULA_DEPTH;
    // ¬(suc → ¬(suc → …)): parentheses under a negation, nesting on the right.
    let mut f = Formula::Suc;
    while f.depth() + 2 <= n {
        f = Formula::Implies(Box::new(Formula::Suc), Box::new(f)).not();
    }
    // B[R] … B[R] in(c): a formula of depth 25 around a constraint of depth 40.
    let mut c = Expr::Assign(b.container, 0);
    while c.depth() < 40 {
        c = Expr::Implies(Box::new(Expr::Assign(b.drink, 1)), Box::new(c));
    }
    assert!(parse_constraint(&c.display(b.lang.vocabulary()).to_string(), b.lang.vocabulary()).is_ok());
    let c = b.lang.intern(&c, ConstraintKind::Query).unwrap();
    let mut g = Formula::In(c);
    while g.depth() < 25 {
        g = g.believed_by(b.r);
    }
    let mut failures = Vec::new();
    for f in [f, g] {
        assert!(f.depth() <= n);
        let text = f.display(&b.lang).to_string();
        match parse_formula(&text, &mut b.lang) {
            Ok(back) => assert_eq!(back, f),
            Err(e) => failures.push(format!("depth {}: {e}", f.depth())),
        }
    }
    assert!(failures.is_empty(), "formulas within the depth limit do not parse back: {failures:?}");
}
