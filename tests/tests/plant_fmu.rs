//! The packaged DhtPlant.fmu through the C ABI: an open-loop engine start.
//!
//! Synchronizer in neutral, the ISG holds the input shaft near the speed of
//! the paper's event (1076 r/min, 24.6 km/h in gear 1) with a P law written
//! here (a gain low enough for the bus and MCU delays of the realistic
//! default plant), the clutch gets 10 % of its maximum pressure, ignition is enabled;
//! the engine must crank to 751 r/min, fire, and the clutch must lock.

use host::{packaged_fmu, Fmu};

const RPM: f64 = std::f64::consts::PI / 30.0;

#[test]
fn open_loop_engine_start_through_the_c_abi() {
    let fmu = Fmu::load(packaged_fmu("DhtPlant")).expect("load DhtPlant.fmu");
    assert_eq!(fmu.model_identifier(), "DhtPlant");
    let mut plant = fmu.instantiate("plant").expect("instantiate");

    let sync_start = fmu.vr("sync_start");
    let v_start = fmu.vr("v_start");
    let p_max = fmu.variable("p_clutch_max").and_then(|v| v.start.clone()).expect("p_clutch_max start");
    let p_max: f64 = p_max.parse().unwrap();
    // Start rolling at 24.6 km/h with the synchronizer in neutral.
    plant.set_integer(&[sync_start], &[0]).unwrap();
    plant.set_real(&[v_start], &[24.6 / 3.6]).unwrap();
    plant.initialize(0.0, None).unwrap();

    let u_real = [fmu.vr("T_isg_req"), fmu.vr("p_clutch_cmd"), fmu.vr("T_eng_req")];
    let ign = fmu.vr("ign_enable");
    let sync_cmd = fmu.vr("sync_cmd");
    let y_real = [fmu.vr("w_eng"), fmu.vr("w_in"), fmu.vr("T_clutch"), fmu.vr("v_veh")];
    let y_int = [fmu.vr("engine_state"), fmu.vr("clutch_state"), fmu.vr("sync_state"), fmu.vr("n_stall")];
    plant.set_integer(&[sync_cmd], &[0]).unwrap();
    plant.set_boolean(&[ign], &[true]).unwrap();

    let h = 0.01;
    let w_hold = 1076.0 * RPM;
    let mut y = [0.0; 4];
    let mut s = [0i32; 4];
    let (mut t_fire, mut t_lock, mut t) = (None, None, 0.0);
    let mut w_in_min = f64::INFINITY;
    while t < 3.0 {
        plant.get_real(&y_real, &mut y).unwrap();
        plant.get_integer(&y_int, &mut s).unwrap();
        let (w_eng, w_in) = (y[0], y[1]);
        if t_fire.is_none() && s[0] == 2 {
            t_fire = Some(t);
            // fired: the engine now leaves the clutch alone to lock
            assert!(w_eng >= 740.0 * RPM, "fired at {:.0} r/min", w_eng / RPM);
        }
        if t_lock.is_none() && s[1] == 2 {
            t_lock = Some(t);
        }
        if t > 0.5 {
            w_in_min = w_in_min.min(w_in);
        }
        // ISG P control on the input shaft, engine asked for a speed-matching torque.
        let t_isg = (3.0 * (w_hold - w_in)).clamp(-150.0, 150.0);
        let t_eng = if s[0] == 2 { (0.5 * (w_in - w_eng) + 15.0).clamp(0.0, 80.0) } else { 0.0 };
        let p = if t_lock.is_some() { p_max } else { 0.1 * p_max };
        plant.set_real(&u_real, &[t_isg, p, t_eng]).unwrap();
        plant.do_step(t, h).unwrap();
        t += h;
    }
    let t_fire = t_fire.expect("the engine never fired");
    let t_lock = t_lock.expect("the clutch never locked");
    eprintln!("crank 0 -> 751 r/min: {t_fire:.2} s, clutch locked at {t_lock:.2} s");
    // bus latency, 20 ms hydraulic dead time, 80 ms fill and the lag before the clutch bites
    assert!((0.2..=0.5).contains(&t_fire), "crank to 751 r/min took {t_fire:.3} s");
    assert!(t_lock > t_fire && t_lock < 2.5, "clutch locked at {t_lock:.2} s (fired at {t_fire:.2} s)");
    plant.get_real(&y_real, &mut y).unwrap();
    plant.get_integer(&y_int, &mut s).unwrap();
    assert_eq!(s[3], 0, "the engine stalled");
    assert_eq!(s[2], 0, "the synchronizer must still be in neutral");
    assert!((y[0] - y[1]).abs() < 1e-9, "locked clutch: w_eng {} != w_in {}", y[0], y[1]);
    assert!((y[1] - w_hold).abs() < 30.0 * RPM, "input shaft at {:.0} r/min", y[1] / RPM);
    assert!(w_in_min > 700.0 * RPM, "the ISG let the input shaft fall to {:.0} r/min", w_in_min / RPM);
    // neutral: the vehicle only coasts, it is not driven or dragged by the start
    assert!(y[3] < 24.6 / 3.6 && y[3] > 20.0 / 3.6, "v_veh {:.2} m/s", y[3]);
    plant.terminate().unwrap();
}
