use std::path::PathBuf;
fn main() {
    let name = std::env::args().nth(1).unwrap();
    let s = wmr_studies::builtin::builtin(&name).unwrap();
    let o = wmr_studies::output::run(&s);
    println!("{:?}", o.result);
    wmr_studies::output::write(&PathBuf::from("out").join(&name), &s, &o).unwrap();
    for w in o.metrics.results() {
        println!(
            "{} rms {:.6} max {:.6} tv {:.3} peak {:.3}",
            w.name, w.position.rms, w.position.max, w.torque_tv, w.peak_torque
        );
    }
}
