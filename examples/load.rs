fn main() {
    let m = quadbal::Model::from_file("models/starleth.toml").unwrap();
    println!("{} {} {}", m.name, m.total_mass(), m.source.sha256);
    let bad = std::fs::read_to_string("models/starleth.toml").unwrap().replace("mass = 2.0", "mass = -2.0");
    println!("{}", quadbal::Model::from_toml_str(&bad, "x.toml").unwrap_err());
    let bad = std::fs::read_to_string("models/starleth.toml").unwrap().replace("mass = 2.0", "masss = 2.0");
    println!("{}", quadbal::Model::from_toml_str(&bad, "x.toml").unwrap_err());
    let bad = std::fs::read_to_string("models/starleth.toml").unwrap().replace("[legs.RH]", "[legs.XX]");
    println!("{}", quadbal::Model::from_toml_str(&bad, "x.toml").unwrap_err());
}
