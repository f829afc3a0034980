//! Print the record of a run at full precision (one line per row, values in
//! shortest round-trip form), for bit-level comparisons with the Python
//! harness: `cargo run --release -p master --example dump_record --
//! <plant.fmu> <controller.fmu> <t_stop>`.
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    assert!(a.len() == 3, "usage: dump_record <plant.fmu> <controller.fmu> <t_stop>");
    let cycle = master::cycle::load_wltc(None).unwrap();
    let t_stop: f64 = a[2].parse().unwrap();
    let res = master::simulate(a[0].as_ref(), a[1].as_ref(), &cycle, t_stop, &Default::default()).unwrap();
    let r = &res.record;
    let (mr, mi) = (r.real_names.len(), r.int_names.len());
    println!("time,v_target,{},{}", r.real_names.join(","), r.int_names.join(","));
    for k in 0..r.len() {
        let mut line = format!("{:?},{:?}", r.time[k], r.v_target[k]);
        for x in &r.reals[k * mr..(k + 1) * mr] {
            line.push_str(&format!(",{x:?}"));
        }
        for i in &r.ints[k * mi..(k + 1) * mi] {
            line.push_str(&format!(",{i}"));
        }
        println!("{line}");
    }
}
