//! Marker-set presets resolve the labels of each set; substitutions are reported.
#![allow(missing_docs)]

use poise::{MarkerMap, Preset, Role, Substitutions};

#[test]
fn presets_resolve_their_own_names() {
    let pig = ["Subj:LASI", "RASI", "SACR", "LHEE", "LTOE", "RHEE", "RTOE"];
    let m = MarkerMap::resolve(Preset::PlugInGait, pig);
    assert_eq!(
        m.column(Role::LeftAsis),
        Some(0),
        "Subject: prefix stripped"
    );
    assert_eq!(m.column(Role::Sacrum), Some(2));
    assert_eq!(m.column(Role::LeftPsis), None);
    let subs = m.check().unwrap();
    // No PSIS → sacrum; no MT1/MT5/MT2 → toe stands for MT2 which stands for MT1 and MT5.
    for f in [
        Substitutions::SACRUM_FOR_PSIS,
        Substitutions::LEFT_MT2_FOR_MT1,
        Substitutions::LEFT_MT2_FOR_MT5,
        Substitutions::LEFT_TOE_FOR_MT2,
        Substitutions::RIGHT_TOE_FOR_MT2,
    ] {
        assert!(subs.contains(f), "{f:#x} in {:#x}", subs.0);
    }

    let isb = [
        "L_IAS", "L_IPS", "R_IPS", "R_IAS", "L_FCC", "L_FM1", "L_FM2", "L_FM5", "R_FCC", "R_FM1",
        "R_FM2", "R_FM5",
    ];
    let m = MarkerMap::resolve(Preset::Isb, isb);
    let subs = m.check().unwrap();
    assert!(
        subs.contains(Substitutions::LEFT_MT2_FOR_TOE)
            && !subs.contains(Substitutions::LEFT_MT2_FOR_MT1)
    );

    let hbm2 = [
        "LASIS", "RASIS", "LPSIS", "RPSIS", "LHEE", "LMT2", "LMT5", "RHEE", "RMT2", "RMT5", "LTOE",
        "RTOE",
    ];
    let m = MarkerMap::resolve(Preset::Hbm2, hbm2);
    let subs = m.check().unwrap();
    assert!(
        subs.contains(Substitutions::LEFT_MT2_FOR_MT1)
            && !subs.contains(Substitutions::LEFT_MT2_FOR_MT5)
    );

    let osim = [
        "L.ASIS", "R.ASIS", "L.PSIS", "R.PSIS", "L.Heel", "L.MT5", "L.Toe", "R.Heel", "R.MT5",
        "R.Toe",
    ];
    let m = MarkerMap::resolve(Preset::OpenSim, osim);
    let subs = m.check().unwrap();
    assert!(
        subs.contains(Substitutions::RIGHT_MT2_FOR_MT1)
            && subs.contains(Substitutions::RIGHT_TOE_FOR_MT2)
    );

    let fb = [
        "LASI", "RASI", "LPSI", "RPSI", "LCAL", "LMT1", "LMT2", "RCAL", "RMT1", "RMT2",
    ];
    let m = MarkerMap::resolve(Preset::FullBody2009, fb);
    assert_eq!(m.column(Role::RightHeel), Some(7));
    let subs = m.check().unwrap();
    assert!(
        subs.contains(Substitutions::LEFT_MT2_FOR_MT5)
            && !subs.contains(Substitutions::LEFT_MT2_FOR_MT1)
    );
    // Any finds every one of them too.
    for labels in [&pig[..], &isb[..], &hbm2[..], &osim[..], &fb[..]] {
        assert!(
            MarkerMap::resolve(Preset::Any, labels.iter().copied())
                .check()
                .is_ok()
        );
    }
}

#[test]
fn user_mapping_and_missing_roles() {
    let labels = [
        "pelvis_la",
        "pelvis_ra",
        "pelvis_lp",
        "pelvis_rp",
        "lh",
        "lt",
        "rh",
        "rt",
    ];
    let mut m = MarkerMap::resolve(Preset::Any, labels);
    assert_eq!(
        m.check(),
        Err(poise::SettingsError::MissingRole("left ASIS"))
    );
    for (role, name) in [
        (Role::LeftAsis, "pelvis_la"),
        (Role::RightAsis, "pelvis_ra"),
        (Role::LeftPsis, "pelvis_lp"),
        (Role::RightPsis, "pelvis_rp"),
        (Role::LeftHeel, "lh"),
        (Role::LeftToe, "lt"),
        (Role::RightHeel, "rh"),
        (Role::RightToe, "rt"),
    ] {
        assert!(m.map_label(role, name, labels));
    }
    assert!(!m.map_label(Role::Sacrum, "nope", labels));
    assert!(m.check().is_ok());
    // At run time a missing heel is reported, never invented.
    let mut frame = [[0.0, 0.0, 1.0]; 8];
    frame[4] = [f64::NAN; 3];
    let fm = m.read(&frame);
    assert!(fm.feet[0].is_none() && fm.missing.contains(Role::LeftHeel));
    assert_eq!(fm.missing.first(), Some(Role::LeftHeel));
}
