use optimizer::drive::{self, DriveSettings, SampledWindow};
use optimizer::problem::Problem;
#[test]
fn scratch() {
    let problem = Problem::from_file(std::path::Path::new("problems/container-drive.toml")).unwrap();
    let spec = problem.drive.unwrap();
    let settings = DriveSettings::for_problem(&problem);
    let window = SampledWindow::new(&problem).unwrap();
    for _ in 0..3 {
    let t = std::time::Instant::now();
    let f = drive::size_drive(&problem, &spec, &window, &settings, None);
    println!("size {:?} programs {} fits {}", t.elapsed(), f.programs, f.window_fits);
    }
    let t = std::time::Instant::now();
    for _ in 0..10 { std::hint::black_box(optimizer::drive::SpinWindow::spin_window(&window, 0.05, 3.0)); }
    println!("window {:?}", t.elapsed()/10);
    let t = std::time::Instant::now();
    let s = drive::solve(&problem, &spec, &settings).unwrap();
    println!("solve {:?}", t.elapsed());
    let t = std::time::Instant::now();
    for p in &s.points { std::hint::black_box(drive::certify::certify(&problem, &p.design.wheel)); }
    println!("certify serial {:?}", t.elapsed());
}
