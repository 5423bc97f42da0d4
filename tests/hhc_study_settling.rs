//! The HHC study refuses a plant identified from step responses that have not settled
//! (`hhc::nonlinear::study`, issue #28): on a coarse UH-60A at c8513 the (N+1)/rev responses
//! need several revolutions to settle (on the full blade 22.6 % of their mean still moving after
//! 5 revolutions, 2.9 % after 10), so a 2-revolution experiment is an error naming how far from
//! settled it was, unless the options allow it; allowed, the study goes on and reports the same
//! settling at its design stage.

mod common;

use hhc::hhc::nonlinear::study::{study, Stage, StudyOptions, SETTLED};
use hhc::hhc::nonlinear::NonlinearError;
use hhc::model::condition::Condition;

fn options(allow_unsettled: bool) -> StudyOptions {
    let mut o = StudyOptions {
        dpsi_deg: 4.0,
        order: 4,
        allow_unsettled,
        ..Default::default()
    };
    o.experiment.revs = 2;
    o.tune.ga.population = 4;
    o.tune.ga.generations = 1;
    o.run.revs = 2;
    o
}

#[test]
fn an_unsettled_identification_is_an_error_unless_allowed() {
    let m = common::coarse_uh60a();
    let c = Condition::load("c8513").unwrap();
    // both studies at once (the trim dominates; two cores)
    let mut reported = None;
    let (refused, allowed) = std::thread::scope(|sc| {
        let refused = sc.spawn(|| study(&m, &c, &options(false), &mut |_| {}));
        let allowed = study(&m, &c, &options(true), &mut |st| {
            if let Stage::Design { settling } = st {
                reported = settling;
            }
        });
        (refused.join().unwrap(), allowed)
    });
    let s = match refused {
        Err(NonlinearError::Unsettled {
            settling: Some(s),
            limit,
        }) => {
            assert_eq!(limit, SETTLED);
            s
        }
        Err(e) => panic!("expected an unsettled identification, got: {e}"),
        Ok(_) => panic!("a 2-revolution identification was accepted"),
    };
    eprintln!("settling after 2 revolutions: {:.1} %", 100.0 * s);
    assert!(s > SETTLED, "{s}");
    let msg = NonlinearError::Unsettled {
        settling: Some(s),
        limit: SETTLED,
    }
    .to_string();
    assert!(
        msg.contains("did not settle") && msg.contains("limit 5 %"),
        "{msg}"
    );

    assert!(
        !matches!(allowed, Err(NonlinearError::Unsettled { .. })),
        "allowed, the study goes past the settling check"
    );
    if let Err(e) = &allowed {
        eprintln!("allowed: the study went on and stopped later: {e}");
    }
    // the same rotor, trim and experiment: the same settling, reported at the design stage when
    // the plant fit succeeds
    if let Some(r) = reported {
        assert!((r - s).abs() < 1e-12 * s.max(1.0), "{r} vs {s}");
    }
}
