fn main() {
    let lib = pkg_config::Config::new().atleast_version("1.9").probe("octomap").unwrap_or_else(|e| {
        panic!("OctoMap >= 1.9 not found through pkg-config ({e}); install Debian's liboctomap-dev (`make setup`)")
    });
    let mut build = cxx_build::bridge("src/lib.rs");
    build
        .file("src/shim.cc")
        .std("c++17")
        // OctoMap's hot code is header templates compiled here: keep them
        // optimised even in debug builds (about 2x at -O0).
        .opt_level(3)
        // release semantics for OctoMap's header code: no asserts in the hot
        // loops, no debug prints ("Writing N nodes ...") on stderr
        .define("NDEBUG", None)
        // the map must be OctoMap's to the bit: never fuse a multiply and an
        // add (FMA), whatever -march a user's CXXFLAGS bring
        .flag("-ffp-contract=off")
        .flag_if_supported("-Wno-unused-parameter")
        .flag_if_supported("-Wno-deprecated-copy");
    // debug builds, and the `checked` feature, check every bit the tracer
    // marks against its grid
    if std::env::var("PROFILE").as_deref() == Ok("debug") || std::env::var_os("CARGO_FEATURE_CHECKED").is_some() {
        build.define("FOCUSNBV_CHECKED", None);
    }
    for p in &lib.include_paths {
        build.include(p);
    }
    build.compile("focusnbv_octomap_shim");
    println!("cargo::rerun-if-changed=src/lib.rs");
    println!("cargo::rerun-if-changed=src/shim.cc");
    println!("cargo::rerun-if-changed=include/shim.h");
}
