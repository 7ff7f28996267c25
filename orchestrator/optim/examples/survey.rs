//! Seed survey behind the thresholds of `tests/convergence.rs`.
//! `cargo run -p fes-optim --example survey -- <sphere|rastrigin|moga|nsga2> [seeds] [generations] [n]`
use fes_optim::test_functions::*;
use fes_optim::*;

fn vars(n: usize, lo: f64, hi: f64) -> Vec<Variable> {
    (0..n).map(|i| Variable::new(format!("x{i}"), lo, hi)).collect()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let what = a.get(1).map(String::as_str).unwrap_or("sphere");
    let seeds: u64 = a.get(2).and_then(|v| v.parse().ok()).unwrap_or(8);
    let gens: Option<usize> = a.get(3).and_then(|v| v.parse().ok());
    let n: Option<usize> = a.get(4).and_then(|v| v.parse().ok());
    let mut finals = Vec::new();
    for seed in 0..seeds {
        let value = match what {
            "sphere" | "rastrigin" => {
                let f = if what == "sphere" { sphere } else { rastrigin };
                let c = Config::ga(vars(n.unwrap_or(5), -5.12, 5.12), gens.unwrap_or(100));
                let r = optimise(c, seed, batch(move |x| vec![f(x)]), |_, _| Control::Continue).unwrap();
                r.history.last().unwrap().best_so_far[0]
            }
            "moga" | "nsga2" => {
                let (n, objs) = (n.unwrap_or(30), vec!["f1".to_string(), "f2".to_string()]);
                let mut c = if what == "moga" {
                    Config::moga(vars(n, 0.0, 1.0), objs, gens.unwrap_or(100))
                } else {
                    Config::nsga2(vars(n, 0.0, 1.0), objs, gens.unwrap_or(250))
                };
                c.reference_point = Some(vec![1.1, 1.1]);
                let r = optimise(c, seed, batch(zdt1), |_, _| Control::Continue).unwrap();
                r.history.last().unwrap().hypervolume.unwrap() / zdt1_front_hypervolume(1.1, 1.1)
            }
            _ => panic!("unknown problem {what}"),
        };
        println!("{what} seed {seed}: {value:.4e}");
        finals.push(value);
    }
    finals.sort_by(f64::total_cmp);
    println!("min {:.4e} median {:.4e} max {:.4e}", finals[0], finals[finals.len() / 2], finals[finals.len() - 1]);
}
