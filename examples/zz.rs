fn main() {
    let text = std::fs::read_to_string("www/data/bah-plane.json").unwrap();
    let m = flutterlab::Model::from_json_str(&text, Some("b")).unwrap();
    let mut ses = flutterlab::session::Session::new(m.clone()).unwrap();
    let an = ses.analyze().unwrap();
    let t = std::time::Instant::now();
    for _ in 0..200 { std::hint::black_box(flutterlab::report::to_json(&an, &m)); std::hint::black_box(flutterlab::report::branch_data(&an, &m)); }
    println!("to_json + branch_data: {:.1} us", t.elapsed().as_secs_f64() / 200.0 * 1e6);
}
