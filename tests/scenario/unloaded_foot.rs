//! A stance foot that the QP unloads (F = 0) is not a lift-off on the rigid plant: the
//! plant's reconstruction of its force is rounding (about 1e-15 N), which the plant ignores up
//! to `FORCE_ROUNDOFF_ULPS` ulps of the weight. Walking pushes of 200 N along -y, during the
//! crawl's body shift (t = 0.1 s) and during the swing (0.8 s, 0.9 s), unload a foot; before
//! the fix their summaries said `lift_off`, `min_normal_force_n` ~ -1e-15 and a friction ratio
//! of inf. Since LF no longer touches down in the air (issue 12 defect 6, `touchdown.rs`) the
//! pushes during the swing unload no foot any more; only the one during the shift still does,
//! and the swing's pushes are kept for the rest of the checks.

use nalgebra::Vector3;
use quadbal::report::Summary;
use quadbal::scenario::{run, ControllerKind, PlantKind, Scenario};

#[test]
fn an_unloaded_stance_foot_is_not_a_lift_off_on_the_rigid_plant() {
    for start in [0.1, 0.8, 0.9] {
        let mut s = Scenario::resolve("walking-push").unwrap();
        s.plant = PlantKind::Rigid;
        s.controller = ControllerKind::Qp;
        let push = s.push.as_mut().unwrap();
        push.force = quadbal::scenario::PushForce::Newtons(Vector3::new(0.0, -200.0, 0.0));
        push.start = start;
        // The paper's QP, which plans on the friction limit and so unloads a foot.
        s.controller_settings.set("friction_margin", 0.0).unwrap();
        s.controller_settings.set("min_normal_force", 0.0).unwrap();
        let r = run(&s).unwrap();
        let sum = Summary::new(&r.info, &r.samples);
        let tag = format!("push at {start} s");
        assert_eq!(r.info.failure, None, "{tag}");
        // The QP did unload a stance foot (a zero plant force, now exactly zero).
        let unloaded = r.samples.iter().any(|x| {
            x.contacts
                .stance_legs()
                .any(|l| x.force.column(l.index()).norm() == 0.0)
        });
        if start < 0.4 {
            assert!(unloaded, "{tag}: no stance foot was unloaded");
        }
        assert!(sum.recovered, "{tag}: {:?}", sum.not_recovered_because);
        assert!(!sum.lift_off, "{tag}");
        assert_eq!(sum.lift_off_ticks, 0, "{tag}");
        assert!(
            sum.min_normal_force_n >= 0.0,
            "{tag}: {}",
            sum.min_normal_force_n
        );
        let ratio = sum.max_friction_ratio;
        assert!(ratio.is_finite(), "{tag}");
        assert!((ratio - 0.25).abs() < 1e-6, "{tag}: {ratio}");
        assert!(
            !sum.to_json().contains("\"max_friction_ratio\": null"),
            "{tag}"
        );
    }
}
