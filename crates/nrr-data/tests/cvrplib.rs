//! The reader and the `.sol` reader/writer against the CVRPLIB benchmark data in
//! `shared/data/cvrplib`, plus the explicit matrix layouts on small inline files.

use nrr_core::{Instance, Metric, Solution};
use nrr_data::{DataError, format_sol, parse_vrp, read_sol, read_vrp, write_sol};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/cvrplib");
const SETS: [&str; 8] = ["A", "B", "Belgium", "E", "F", "M", "P", "X"];

struct Entry {
    set: &'static str,
    name: String,
    path: PathBuf,
    instance: Instance,
}

fn files(set: &str, ext: &str) -> Vec<PathBuf> {
    let dir = Path::new(DATA).join(set);
    let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    out.sort();
    out
}

/// Every instance, parsed once for all tests of this file.
fn instances() -> &'static [Entry] {
    static ALL: OnceLock<Vec<Entry>> = OnceLock::new();
    ALL.get_or_init(|| {
        let mut all = Vec::new();
        for set in SETS {
            for path in files(set, "vrp") {
                let instance = read_vrp(&path).unwrap_or_else(|e| panic!("{e}"));
                let name = path.file_stem().unwrap().to_string_lossy().into_owned();
                all.push(Entry {
                    set,
                    name,
                    path,
                    instance,
                });
            }
        }
        all
    })
}

fn find(name: &str) -> &'static Entry {
    instances().iter().find(|e| e.name == name).unwrap()
}

/// `name -> n_customers` from a set's `bks.csv`.
fn bks_customers(set: &str) -> BTreeMap<String, usize> {
    let path = Path::new(DATA).join(set).join("bks.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("name,n_customers,"));
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut cols = l.split(',');
            let name = cols.next().unwrap().to_string();
            let n = cols.next().unwrap().parse().unwrap();
            (name, n)
        })
        .collect()
}

#[test]
fn every_instance_parses_with_the_customer_count_of_bks_csv() {
    let all = instances();
    assert_eq!(all.len(), 205);
    for set in SETS {
        let expected = bks_customers(set);
        let got: BTreeMap<String, usize> = all
            .iter()
            .filter(|e| e.set == set)
            .map(|e| (e.name.clone(), e.instance.num_customers()))
            .collect();
        assert_eq!(got, expected, "set {set}");
    }
    for e in all {
        assert_eq!(e.instance.name().trim(), e.name, "{}", e.path.display());
        assert_eq!(e.instance.demand(0), 0);
        let explicit = matches!(e.instance.metric(), Metric::Explicit(_));
        assert_eq!(explicit, e.name == "E-n13-k4" || e.name == "E-n31-k7");
        assert_eq!(e.instance.has_coordinates(), !explicit);
    }
    let flanders = find("Flanders2");
    assert_eq!(flanders.instance.num_customers(), 30_000);
    assert_eq!(flanders.instance.capacity(), 200);
}

#[test]
fn known_values_of_a_few_instances() {
    // X-n101-k25: depot at (365, 689), node 2 at (146, 180) with demand 38, capacity 206.
    let x = &find("X-n101-k25").instance;
    assert_eq!(x.capacity(), 206);
    assert_eq!((x.depot().x, x.depot().y), (365.0, 689.0));
    assert_eq!((x.coord(1).x, x.coord(1).y), (146.0, 180.0));
    assert_eq!(x.demand(1), 38);
    // E-n13-k4 (LOWER_ROW): d(1,0) = 9, d(2,0) = 14, d(2,1) = 21, last entry d(12,11) = 10.
    let e = &find("E-n13-k4").instance;
    assert_eq!(
        (e.dist(1, 0), e.dist(0, 2), e.dist(2, 1), e.dist(11, 12)),
        (9.0, 14.0, 21.0, 10.0)
    );
    assert_eq!(
        (e.capacity(), e.demand(1), e.demand(12)),
        (6000, 1200, 1100)
    );
}

#[test]
fn solutions_validate_except_the_three_known_faulty_files() {
    let mut faulty = BTreeSet::new();
    let mut checked = 0;
    for set in SETS {
        for path in files(set, "sol") {
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let inst = &find(&name).instance;
            let sol = read_sol(&path).unwrap_or_else(|e| panic!("{e}"));
            let claimed = sol.cost.unwrap_or_else(|| panic!("{name}: no Cost line"));
            let valid = sol.solution.validate(inst).is_ok();
            let cost_ok = sol.solution.cost(inst) == claimed;
            if !(valid && cost_ok) {
                faulty.insert(name);
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 205);
    let expected: BTreeSet<String> = ["B-n50-k8", "B-n57-k7", "E-n30-k3"]
        .into_iter()
        .map(String::from)
        .collect();
    assert_eq!(faulty, expected);

    // The kinds of fault documented in shared/data/README.md.
    let load = |name: &str| {
        let path = Path::new(DATA).join(&name[..1]).join(format!("{name}.sol"));
        (read_sol(&path).unwrap(), &find(name).instance)
    };
    let (b50, inst) = load("B-n50-k8");
    assert!(b50.solution.validate(inst).is_err());
    assert_eq!(b50.solution.cost(inst), 1319.0);
    for (name, recomputed) in [("B-n57-k7", 1155.0), ("E-n30-k3", 537.0)] {
        let (sol, inst) = load(name);
        assert_eq!(sol.solution.validate(inst), Ok(()), "{name}");
        assert_eq!(sol.solution.cost(inst), recomputed, "{name}");
    }
}

#[test]
fn sol_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["A-n32-k5", "E-n13-k4", "X-n101-k25", "Leuven1"] {
        let set = find(name).set;
        let original = read_sol(&Path::new(DATA).join(set).join(format!("{name}.sol"))).unwrap();
        let out = dir.path().join(format!("{name}.sol"));
        let cost = original.cost.unwrap();
        write_sol(&out, &original.solution, cost).unwrap();
        let back = read_sol(&out).unwrap();
        assert_eq!(back, original, "{name}");
        assert_eq!(back.solution.validate(&find(name).instance), Ok(()));
    }
    // Fractional costs survive exactly; nothing but the target is left in the directory.
    let sol = Solution::new(vec![vec![2, 1], vec![3]]);
    for cost in [0.1 + 0.2, 1234.5, 1e-9, 98765.4321] {
        let out = dir.path().join("frac.sol");
        write_sol(&out, &sol, cost).unwrap();
        assert_eq!(read_sol(&out).unwrap().cost, Some(cost));
    }
    let mut left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left.len(), 5, "{left:?}");
    assert!(
        left.iter()
            .all(|f| f.ends_with(".sol") && !f.starts_with('.'))
    );
}

#[test]
fn write_failure_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("missing-dir").join("x.sol");
    let err = write_sol(&target, &Solution::new(vec![vec![1]]), 2.0).unwrap_err();
    assert!(matches!(err, DataError::Io { .. }), "{err}");
    assert!(!target.exists());
    // A directory in the way: the rename fails and the temporary file is removed.
    let blocked = dir.path().join("blocked.sol");
    std::fs::create_dir(&blocked).unwrap();
    std::fs::write(blocked.join("keep"), b"x").unwrap();
    assert!(write_sol(&blocked, &Solution::new(vec![vec![1]]), 2.0).is_err());
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("blocked.sol")]);
}

#[test]
fn format_matches_cvrplib() {
    let sol = Solution::new(vec![vec![26, 28, 27], vec![22, 3]]);
    assert_eq!(
        format_sol(&sol, 534.0),
        "Route #1: 26 28 27\nRoute #2: 22 3\nCost 534\n"
    );
    assert_eq!(format_sol(&sol, -0.0).lines().last(), Some("Cost 0"));
}

/// A 4-node symmetric matrix written in `format`, with coordinates or not.
fn explicit_text(format: &str, weights: &str, coords: bool) -> String {
    let coords = if coords {
        "NODE_COORD_SECTION\n1 0 0\n2 1 0\n3 2 0\n4 3 0\n"
    } else {
        ""
    };
    format!(
        "NAME: m\r\nTYPE: CVRP\r\nDIMENSION: 4\r\nEDGE_WEIGHT_TYPE: EXPLICIT\r\n\
         EDGE_WEIGHT_FORMAT: {format}\r\nCAPACITY: 10\r\nEDGE_WEIGHT_SECTION\r\n{weights}\r\n\
         {coords}DEMAND_SECTION\r\n1 0\r\n2 1\r\n3 2\r\n4 3\r\nDEPOT_SECTION\r\n1\r\n-1\r\n"
    )
}

#[test]
fn explicit_matrix_layouts_agree() {
    // d(1,0)=1 d(2,0)=2 d(2,1)=3 d(3,0)=4 d(3,1)=5 d(3,2)=6
    let layouts = [
        ("LOWER_ROW", "1 2 3\n 4 5 6"),
        ("UPPER_COL", "1\t2 3 4 5 6"),
        ("LOWER_DIAG_ROW", "0\n1 0\n2 3 0\n4 5 6 0"),
        ("UPPER_ROW", "1 2 4\n3 5\n6"),
        ("LOWER_COL", "1 2 4 3 5 6"),
        ("UPPER_DIAG_ROW", "0 1 2 4\n0 3 5 0\n6 0"),
        ("FULL_MATRIX", "0 1 2 4\n1 0 3 5\n2 3 0 6\n4 5 6 0"),
    ];
    for (format, weights) in layouts {
        for coords in [false, true] {
            let text = explicit_text(format, weights, coords);
            let inst = parse_vrp(&text, Path::new("m.vrp")).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(inst.has_coordinates(), coords, "{format}");
            let mut k = 1.0;
            for i in 1..4 {
                for j in 0..i {
                    assert_eq!(inst.dist(i, j), k, "{format}: d({i},{j})");
                    assert_eq!(inst.dist(j, i), k, "{format}: d({j},{i})");
                    k += 1.0;
                }
            }
        }
    }
    let asym = explicit_text("FULL_MATRIX", "0 1 2 4\n1 0 3 5\n2 3 0 6\n4 5 7 0", false);
    let msg = parse_vrp(&asym, Path::new("m.vrp"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("m.vrp:11: EDGE_WEIGHT_SECTION:") && msg.contains("symmetric"),
        "{msg}"
    );
    let short = explicit_text("LOWER_ROW", "1 2 3 4 5", false);
    let msg = parse_vrp(&short, Path::new("m.vrp"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("m.vrp:9: EDGE_WEIGHT_SECTION:") && msg.contains("5 of the 6"),
        "{msg}"
    );
    let long = explicit_text("LOWER_ROW", "1 2 3 4 5 6 7", false);
    let msg = parse_vrp(&long, Path::new("m.vrp"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("m.vrp:8: EDGE_WEIGHT_SECTION:") && msg.contains("more than"),
        "{msg}"
    );
}
