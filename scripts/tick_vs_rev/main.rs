//! The tick set of every robot with four feet down, as the controller's tick computed it at an
//! older revision (`all_terms` then `contact_terms`, that revision's generated code) and as it
//! computes it now (`tick_terms`, the work tree's): blocks of 1000 calls cycling through 64
//! states drawn as benches/robots.rs draws them (the nominal stance, the body within 5 cm and
//! 0.2 rad, joints within 0.2 rad, rates in [-1, 1]), timed as benches/pinocchio/tick_set.cpp
//! times Pinocchio's, the old and the new block by block in turn so that both see the same load
//! on a shared machine. Prints the median ns per call of each. Built and run by
//! scripts/bench_tick_vs_rev.sh.
use std::hint::black_box;
use std::time::Instant;

fn nominal(text: &str) -> [f64; 18] {
    let mut q = [0.0; 18];
    let bh = text.lines().find(|l| l.starts_with("base_height")).unwrap();
    q[2] = bh.split('=').nth(1).unwrap().trim().split_whitespace().next().unwrap().parse().unwrap();
    for (l, leg) in ["LF", "RF", "LH", "RH"].iter().enumerate() {
        let start = text.find(&format!("[legs.{leg}]")).unwrap();
        let line = text[start..].lines().find(|l| l.starts_with("nominal_angles")).unwrap();
        let inner = &line[line.find('[').unwrap() + 1..line.find(']').unwrap()];
        for (j, x) in inner.split(',').enumerate() {
            q[6 + 3 * l + j] = x.trim().parse().unwrap();
        }
    }
    q
}

struct Out { m: [f64; 324], h: [f64; 18], p: [f64; 12], j: [f64; 216], det: [f64; 4], chi: [f64; 324], cv: [f64; 18] }

macro_rules! robot {
    ($name:expr, $old:ident, $new:ident) => {{
        let q0 = nominal($new::MODEL_TEXT);
        let mut s = 7u64;
        let mut rnd = || { s ^= s << 13; s ^= s >> 7; s ^= s << 17; (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0 };
        let states: Vec<([f64; 18], [f64; 18], [f64; 18])> = (0..64).map(|_| {
            let q: [f64; 18] = std::array::from_fn(|i| q0[i] + if i < 3 { 0.05 } else { 0.2 } * rnd());
            let v: [f64; 18] = std::array::from_fn(|_| rnd());
            let mut v_ind = [0.0; 18];
            v_ind[..6].copy_from_slice(&v[..6]); // 4 feet: v_ind is the body's rates
            (q, v, v_ind)
        }).collect();
        let mut o = Out { m: [0.0; 324], h: [0.0; 18], p: [0.0; 12], j: [0.0; 216], det: [0.0; 4], chi: [0.0; 324], cv: [0.0; 18] };
        let old_set = $old::ContactSet::from_bits(15).unwrap();
        let new_set = $new::ContactSet::from_bits(15).unwrap();
        let (mut t_old, mut t_new) = (Vec::new(), Vec::new());
        for b in 0..450 {
            let t = Instant::now();
            for c in 0..1000usize {
                let (q, v, vi) = &states[c & 63];
                $old::all_terms(black_box(q), black_box(v), &mut o.m, &mut o.h, &mut o.p, &mut o.j, &mut o.det);
                $old::contact::contact_terms(old_set, black_box(q), black_box(vi), &mut o.chi, &mut o.cv);
                black_box(&o);
            }
            let e_old = t.elapsed().as_secs_f64();
            let t = Instant::now();
            for c in 0..1000usize {
                let (q, v, _) = &states[c & 63];
                $new::contact::tick_terms(new_set, black_box(q), black_box(v), &mut o.m, &mut o.h, &mut o.p, &mut o.j, &mut o.det, &mut o.chi, &mut o.cv);
                black_box(&o);
            }
            let e_new = t.elapsed().as_secs_f64();
            if b >= 50 { t_old.push(e_old * 1e6); t_new.push(e_new * 1e6); }
        }
        t_old.sort_by(|a, b| a.partial_cmp(b).unwrap());
        t_new.sort_by(|a, b| a.partial_cmp(b).unwrap());
        println!("{} {:.1} {:.1}", $name, t_old[200], t_new[200]);
    }};
}

fn main() {
    println!("# robot old_two_calls_ns new_tick_terms_ns (median of 400 blocks of 1000 calls, interleaved)");
    include!(concat!(env!("OUT_DIR"), "/robots.rs"));
}
