fn main() {
    let path = std::env::args().nth(1).unwrap();
    let p = slungwheel_optimizer::problem::Problem::from_file(std::path::Path::new(&path)).unwrap();
    let s = slungwheel_optimizer::SolveSettings::for_problem(&p);
    let sol = slungwheel_optimizer::solve(&p, &s, &|_, _| {}).unwrap();
    println!(
        "{:?} evals={} secs={}",
        matches!(sol.status, slungwheel_optimizer::Status::Optimal),
        sol.margin_evaluations,
        sol.seconds
    );
    if let slungwheel_optimizer::Status::Infeasible(d) = &sol.status {
        println!("{d:?}");
    }
    for pt in &sol.points {
        println!(
            "W1={:.3} r={:.4} w={:.3} tip={:.2} E={:.6e} lat={:.6} @({:.4},{:.2}) lon={:.4} {:?}",
            pt.wheel_weight,
            pt.wheel.radius,
            pt.wheel.spin,
            pt.wheel.tip_speed(),
            pt.spin_energy,
            pt.certificate.lateral.value,
            pt.certificate.lateral.drag_to_weight,
            pt.certificate.lateral.cable_length,
            pt.certificate.longitudinal.value,
            pt.active
        );
    }
}
