//! The controllers' cycle target speed `v_target` through the C ABI (both
//! interfaces): a value outside 0 .. 250 km/h (the drive-cycle readers'
//! limit, declared in modelDescription.xml) is refused by the setter with a
//! message naming the variable, the instance stays usable, and a drive with
//! targets inside it steps as before. A huge finite target used to overflow
//! the driver model's reference filter into NaN and panic inside the step.

mod common;

use common::*;
use host::FmiVersion;

fn refuses_targets_outside_the_range(version: FmiVersion) {
    for id in CONTROLLERS {
        let l = load_as(id, version);
        let vr = l.fmu.vr("v_target");
        let mut inst = l.instantiate("v-target");
        inst.initialize(0.0, None).unwrap();
        for bad in [-1.7e308, -0.1, 69.5, 1.7e308] {
            assert!(inst.set_real(&[vr], &[bad]).is_err(), "{id}: v_target = {bad} accepted");
            let log = inst.log();
            let last = log.last().expect("a message");
            assert!(
                last.message.contains("'v_target'")
                    && (last.message.contains("maximum") || last.message.contains("minimum")),
                "{id}: {}",
                last.message
            );
        }
        // usable afterwards: a drive up to 250 km/h steps
        let mut t = 0.0;
        for k in 0..300 {
            inst.set_real(&[vr], &[(k as f64 * 0.25).min(250.0 / 3.6)]).unwrap();
            inst.do_step(t, 0.01).unwrap();
            t += 0.01;
        }
        assert!(inst.real(l.fmu.vr("T_dem")).unwrap().is_finite(), "{id}: demand not finite");
    }
}

crate::abi_tests! {
    v_target_outside_its_range_is_refused_fmi2,
        v_target_outside_its_range_is_refused_fmi3 => refuses_targets_outside_the_range();
}
