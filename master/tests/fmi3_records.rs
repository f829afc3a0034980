//! FMI 3.0 against FMI 2.0 through dht-master: the packaged plant with each
//! packaged controller, both loaded from `dist/fmi3/` (host's FMI 3.0
//! functions) and from `dist/` (FMI 2.0), co-simulated over the first 90 s
//! of WLTC class 3b (the first accelerations, stops and E-to-H switches of
//! the low phase), in both exchange orders: the records are identical bit
//! for bit (every time, v_target, every Real column by its bits, every
//! Integer and Boolean column), and so are the column names.
//!
//! The whole cycle is compared the same way by hand (see
//! master/README.md: `dht-master run --fmi-version 3`).

use host::{packaged_fmu_of, FmiVersion, Fmu};
use master::cosim::Record;
use master::cycle::load_wltc;
use master::{simulate, Options};

const T_STOP: f64 = 90.0;

fn record(ctrl: &str, version: FmiVersion, jacobi: bool) -> Record {
    let cycle = load_wltc(None).expect("WLTC class 3b");
    let opts = Options { jacobi, ..Options::default() };
    let (plant, ctrl_path) = (packaged_fmu_of("DhtPlant", version), packaged_fmu_of(ctrl, version));
    for p in [&plant, &ctrl_path] {
        assert_eq!(Fmu::load(p).expect("load").fmi_version(), version, "{}", p.display());
    }
    simulate(&plant, &ctrl_path, &cycle, T_STOP, &opts).unwrap_or_else(|e| panic!("{ctrl} FMI {version}: {e}")).record
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

fn assert_identical(ctrl: &str, jacobi: bool) {
    let (r2, r3) = (record(ctrl, FmiVersion::V2, jacobi), record(ctrl, FmiVersion::V3, jacobi));
    let what = format!("{ctrl} (jacobi {jacobi})");
    assert!(r2.len() >= (T_STOP / 0.01) as usize, "{what}: {} rows", r2.len());
    assert_eq!((&r2.real_names, &r2.int_names), (&r3.real_names, &r3.int_names), "{what}: columns");
    assert_eq!(bits(&r2.time), bits(&r3.time), "{what}: time");
    assert_eq!(bits(&r2.v_target), bits(&r3.v_target), "{what}: v_target");
    let nr = r2.real_names.len();
    if let Some(k) = r2.reals.iter().zip(&r3.reals).position(|(a, b)| a.to_bits() != b.to_bits()) {
        panic!(
            "{what}: {} differs at t = {} s: FMI 2.0 {} FMI 3.0 {}",
            r2.real_names[k % nr],
            r2.time[k / nr],
            r2.reals[k],
            r3.reals[k]
        );
    }
    assert_eq!(r2.reals.len(), r3.reals.len(), "{what}: Real values");
    let ni = r2.int_names.len();
    if let Some(k) = r2.ints.iter().zip(&r3.ints).position(|(a, b)| a != b) {
        panic!(
            "{what}: {} differs at t = {} s: FMI 2.0 {} FMI 3.0 {}",
            r2.int_names[k % ni],
            r2.time[k / ni],
            r2.ints[k],
            r3.ints[k]
        );
    }
    assert_eq!(r2.ints.len(), r3.ints.len(), "{what}: Integer values");
    // the run did something: the car moved
    let v = r2.real("v_veh").expect("v_veh");
    assert!(v.iter().any(|&x| x > 5.0), "{what}: the vehicle did not move");
}

#[test]
fn coordinated_fmi3_records_equal_fmi2() {
    assert_identical("DhtCoordinatedController", false);
    assert_identical("DhtCoordinatedController", true);
}

#[test]
fn baseline_fmi3_records_equal_fmi2() {
    assert_identical("DhtBaselineController", false);
    assert_identical("DhtBaselineController", true);
}
