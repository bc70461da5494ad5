use epike::kb::Reasoner;
use epike::logic::*;
use epike::model::*;
use std::rc::Rc;

#[test]
fn case1_statements() {
    let mut voc = Vocabulary::new();
    let c = voc.add_variable("container", &["mug", "glass"]).unwrap();
    let d = voc.add_variable("drink", &["coffee", "juice"]).unwrap();
    voc.add_time_point("e_mug", vec![(c, 0)]).unwrap();
    voc.add_time_point("e_glass", vec![(c, 1)]).unwrap();
    voc.add_time_point("e_coffee", vec![(d, 0)]).unwrap();
    voc.add_time_point("e_juice", vec![(d, 1)]).unwrap();
    let mut lang = Language::new(voc, &["R", "H"]).unwrap();
    let c1 = parse_constraint("(mug & coffee) | (glass & juice)", lang.vocabulary()).unwrap();
    let c1 = lang.add_named("C1", &c1, Some("mug with coffee"), ConstraintKind::Task).unwrap();
    let mut r = Reasoner::new(&lang);
    let w1 = r.kb([c1]);
    let w2 = r.kb([]);
    let order =
        Plausibility::from_levels(2, &[vec![vec![vec![0]], vec![vec![1]]], vec![vec![vec![1], vec![0]]]]).unwrap();
    let m = PlausibilityModel::new(vec![w1, w2], vec!["w1".into(), "w2".into()], order).unwrap();
    let s = State::new(Rc::new(m), vec![0]).unwrap();
    for (f, want) in [
        ("B[R] in((container=mug & drink=coffee) | (container=glass & drink=juice))", true),
        ("B[R] B[H] !in((mug & coffee) | (glass & juice))", true),
        ("!B[R] entailed(mug & coffee)", true),
        ("B[R] !sat(mug & juice) & B[R] B[H] sat(mug & juice)", true),
        ("B[H] in(C1)", false),
    ] {
        let phi = parse_formula(f, &mut lang).unwrap();
        println!("{}", phi.display(&lang));
        assert_eq!(s.satisfies(&lang, &mut r, &phi), want, "{f}");
    }
    let inc1 = parse_formula("in(C1)", &mut lang).unwrap();
    let expl = epike::update::actions::explanation(&lang, AgentId(0), inc1).unwrap();
    let s2 = s.update(&lang, &mut r, &expl).unwrap();
    let phi = parse_formula("B[H] in(C1)", &mut lang).unwrap();
    assert!(s2.satisfies(&lang, &mut r, &phi));
    assert_eq!(s2.model().len(), 1);
}
