//! The binary under hostile conditions: planted symlinks, long names,
//! signals mid-bake, outputs that collide, closed pipes and full disks.

mod common;

use common::{bin, files as names, proctex};
use predicates::prelude::*;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

#[cfg(unix)]
#[test]
fn a_planted_symlink_at_a_temporary_name_is_never_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, b"precious").unwrap();
    // The old scheme's names (`.NAME.PID.tmp`) for the next few thousand
    // process ids: the child's id is among them on a quiet machine, and a
    // correct writer never opens any of them anyway.
    let me = std::process::id();
    let mut planted = Vec::new();
    for pid in me..me + 2000 {
        let p = dir.path().join(format!(".out.png.{pid}.tmp"));
        std::os::unix::fs::symlink(&victim, &p).unwrap();
        planted.push(p);
    }
    proctex()
        .args(["bake", "checker", "--size", "8", "-o"])
        .arg(dir.path().join("out.png"))
        .assert()
        .success();
    assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
    for p in &planted {
        assert!(p.symlink_metadata().unwrap().file_type().is_symlink());
    }
    assert_eq!(names(dir.path()).len(), planted.len() + 2);
}

#[test]
fn a_250_byte_output_name_works() {
    let dir = tempfile::tempdir().unwrap();
    let name = format!("{}.png", "a".repeat(246));
    assert_eq!(name.len(), 250);
    proctex()
        .args(["bake", "checker", "--size", "8", "-o"])
        .arg(dir.path().join(&name))
        .assert()
        .success();
    assert_eq!(names(dir.path()), [name]);
}

/// Starts a long bake, waits for its temporary file, sends `signal` and
/// returns the exit code; the folder must then be empty.
#[cfg(unix)]
fn interrupt_a_bake(signal: &str) -> Option<i32> {
    let dir = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new(bin())
        .args(["bake", "marble", "--size", "30000x30000", "-q", "-o"])
        .arg(dir.path().join("big.png"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while names(dir.path()).is_empty() {
        assert!(Instant::now() < deadline, "no temporary file appeared");
        assert!(child.try_wait().unwrap().is_none(), "the bake ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    // Let it evaluate and write for a moment.
    std::thread::sleep(Duration::from_millis(300));
    let ok = std::process::Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("the bake did not stop after {signal}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(names(dir.path()), Vec::<String>::new(), "after {signal}");
    status.code()
}

#[cfg(unix)]
#[test]
fn sigterm_and_sigint_mid_bake_leave_no_temporary_file() {
    assert_eq!(interrupt_a_bake("-TERM"), Some(143));
    assert_eq!(interrupt_a_bake("-INT"), Some(130));
}

#[test]
fn two_outputs_naming_one_file_are_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("a.png");
    let same = dir.path().join(".").join("a.png");
    proctex()
        .args(["spectrum", "fbm", "--size", "16", "-o"])
        .arg(&png)
        .arg("--csv")
        .arg(&same)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("same file"));
    assert!(names(dir.path()).is_empty());
}

/// Runs `args` with standard output a pipe whose reader is already closed.
#[cfg(unix)]
fn into_closed_pipe(args: &[&str]) -> std::process::Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    std::process::Command::new(bin())
        .args(args)
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_quietly_with_exit_0() {
    for args in [
        &["list"][..],
        &["list", "--names"],
        &["show", "marble"],
        &["nodes"],
        &["nodes", "--markdown"],
        &["nodes", "perlin"],
        &["--help"],
        &["bake", "--help"],
        &["--version"],
    ] {
        let out = into_closed_pipe(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert_eq!(String::from_utf8_lossy(&out.stderr), "", "{args:?}");
    }
}

/// Runs `args` with standard output (or error) on `/dev/full`.
#[cfg(target_os = "linux")]
fn into_full_disk(args: &[&str], stderr: bool) -> std::process::Output {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let mut cmd = std::process::Command::new(bin());
    cmd.args(args);
    if stderr {
        cmd.stderr(full()).stdout(Stdio::piped());
    } else {
        cmd.stdout(full()).stderr(Stdio::piped());
    }
    cmd.output().unwrap()
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_exit_2_with_a_message() {
    for args in [
        &["list"][..],
        &["show", "marble"],
        &["nodes"],
        &["nodes", "--markdown"],
        &["--help"],
        &["show", "--help"],
        &["--version"],
    ] {
        let out = into_full_disk(args, false);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("cannot write to standard output") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stderr_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    // A failed command still exits 2 (its report went nowhere).
    let out = into_full_disk(&["bake", "marbel", "-o", "x.png"], true);
    assert_eq!(out.status.code(), Some(2));
    let out = into_full_disk(&["bake", "--no-such-flag"], true);
    assert_eq!(out.status.code(), Some(2));
    // Gallery progress lines into a full stderr: the gallery is written.
    let gallery = dir.path().join("g");
    let g = gallery.to_str().unwrap();
    let out = into_full_disk(&["gallery", "--size", "8", "-o", g], true);
    assert_eq!(out.status.code(), Some(0));
    assert!(gallery.join("index.html").is_file());
}

#[test]
fn too_many_threads_are_refused_when_the_command_line_is_read() {
    let dir = tempfile::tempdir().unwrap();
    proctex()
        .args([
            "bake",
            "checker",
            "--size",
            "8",
            "--threads",
            "100000",
            "-o",
        ])
        .arg(dir.path().join("x.png"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--threads").and(predicate::str::contains("per core")));
    assert!(names(dir.path()).is_empty());
}

#[test]
fn work_above_the_budget_is_refused_with_the_value_that_allows_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.png");
    // 512^2 pixels x 10^6 iterations: 2.6e11 samples.
    let desc = dir.path().join("m.toml");
    std::fs::write(
        &desc,
        "version = 1\noutput = \"m\"\n[nodes.m]\ntype = \"mandelbrot\"\nmax_iter = 1000000\n",
    )
    .unwrap();
    proctex()
        .arg("bake")
        .arg(&desc)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("--budget 2.7e11")
                .and(predicate::str::contains("`m` (mandelbrot)")),
        );
    // Reaction-diffusion: steps x cells, refused before the simulation.
    proctex()
        .args([
            "bake",
            "reaction-spots",
            "--set",
            "v.steps=10000000",
            "--set",
            "v.width=4096",
            "--set",
            "v.height=4096",
            "-o",
        ])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--budget"));
    assert_eq!(names(dir.path()), ["m.toml"]);
    // A small budget refuses a cheap bake; the suggested value allows it.
    let small = proctex()
        .args(["bake", "fbm", "--size", "64", "--budget", "1000", "-o"])
        .arg(&out)
        .assert()
        .code(2)
        .get_output()
        .stderr
        .clone();
    let msg = String::from_utf8(small).unwrap();
    let suggested = msg
        .split("--budget ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap()
        .to_owned();
    proctex()
        .args(["bake", "fbm", "--size", "64", "--budget", &suggested, "-o"])
        .arg(&out)
        .assert()
        .success();
}

#[test]
fn the_old_output_option_of_bake_explains_the_rename() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in ["bake", "normalmap"] {
        proctex()
            .args([cmd, "fbm", "--output", "height", "-o"])
            .arg(dir.path().join("x.png"))
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--output-name height"));
    }
    assert!(names(dir.path()).is_empty());
    // -o/--out names the file on every command that writes one.
    proctex()
        .args([
            "render", "basic", "--size", "8x6", "--spp", "1", "-q", "--out",
        ])
        .arg(dir.path().join("r.png"))
        .assert()
        .success();
    proctex()
        .args([
            "bake",
            "fbm",
            "--size",
            "8",
            "--output-name",
            "height",
            "--out",
        ])
        .arg(dir.path().join("h.png"))
        .assert()
        .success();
}

#[test]
fn nan_and_infinity_never_reach_an_exr_or_npy_file() {
    let dir = tempfile::tempdir().unwrap();
    let desc = dir.path().join("inf.toml");
    std::fs::write(
        &desc,
        "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"mul\"\na = 1e300\nb = 10\n",
    )
    .unwrap();
    for ext in ["exr", "npy"] {
        proctex()
            .arg("bake")
            .arg(&desc)
            .args(["--size", "8", "-o"])
            .arg(dir.path().join(format!("x.{ext}")))
            .assert()
            .code(2)
            .stderr(predicate::str::contains("pixel (0, 0) is inf"));
    }
    assert_eq!(names(dir.path()), ["inf.toml"]);
    // PNG clamps (documented): the same bake succeeds.
    proctex()
        .arg("bake")
        .arg(&desc)
        .args(["--size", "8", "-o"])
        .arg(dir.path().join("x.png"))
        .assert()
        .success();
}

#[test]
fn errors_in_a_builtin_preset_say_so_and_how_to_get_its_file() {
    let dir = tempfile::tempdir().unwrap();
    proctex()
        .args(["bake", "marble", "--set", "marble.octavs=3", "-o"])
        .arg(dir.path().join("x.png"))
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("built-in preset `marble`:")
                .and(predicate::str::contains(
                    "proctex show marble > marble.toml",
                ))
                .and(predicate::str::contains("marble.toml:").not()),
        );
}

#[test]
fn a_file_named_like_a_preset_is_announced() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("checker"),
        "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"constant\"\nvalue = 0.5\n",
    )
    .unwrap();
    proctex()
        .current_dir(dir.path())
        .args(["bake", "checker", "--size", "4", "-o", "x.png"])
        .assert()
        .success()
        .stderr(predicate::str::contains("using the file 'checker'"));
    // -q keeps it quiet.
    proctex()
        .current_dir(dir.path())
        .args(["bake", "checker", "--size", "4", "-q", "-o", "x.png"])
        .assert()
        .success()
        .stderr("");
    // spectrum reads names the same way, and says so the same way.
    for (quiet, note) in [(false, true), (true, false)] {
        let mut cmd = proctex();
        cmd.current_dir(dir.path())
            .args(["spectrum", "checker", "--size", "16", "-o", "s.png"]);
        if quiet {
            cmd.arg("-q");
        }
        let out = cmd.assert().success().get_output().stderr.clone();
        let text = String::from_utf8_lossy(&out);
        assert_eq!(text.contains("using the file 'checker'"), note, "{text}");
    }
}

/// What a terminal shows while `proctex args` runs in `dir` with its
/// standard output and error on a pseudo-terminal (util-linux's `script`,
/// Debian's essential bsdutils package).
#[cfg(target_os = "linux")]
fn on_terminal(dir: &Path, args: &[&str]) -> String {
    let quote = |s: &str| format!("'{}'", s.replace('\'', r"'\''"));
    let mut line = quote(&bin().to_string_lossy());
    for a in args {
        line.push(' ');
        line.push_str(&quote(a));
    }
    let out = std::process::Command::new("script")
        .args(["-q", "-e", "-c", &line, "/dev/null"])
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect(
            "util-linux `script` runs the binary on a pseudo-terminal (apt-get install bsdutils)",
        );
    assert!(out.status.success(), "{args:?}: {out:?}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[cfg(target_os = "linux")]
#[test]
fn table_progress_bars_show_on_a_terminal_unless_quiet() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("rd.toml"),
        "version = 1\noutput = \"g\"\n[nodes.r]\ntype = \"gray_scott\"\n\
         width = 96\nheight = 96\nsteps = 4000\n[nodes.g]\ntype = \"grey\"\ninput = \"r\"\n",
    )
    .unwrap();
    let bake = ["bake", "rd.toml", "--size", "8", "-o", "x.png"];
    let shown = on_terminal(dir.path(), &bake);
    assert!(
        shown.contains("steps"),
        "no reaction-diffusion bar on a terminal: {shown:?}"
    );
    let mut quiet = bake.to_vec();
    quiet.push("-q");
    let hidden = on_terminal(dir.path(), &quiet);
    assert!(!hidden.contains("steps"), "-q still drew a bar: {hidden:?}");
    // spectrum's -q reaches the same bars.
    let spectrum = ["spectrum", "rd.toml", "--size", "16", "-q", "-o", "s.png"];
    let hidden = on_terminal(dir.path(), &spectrum);
    assert!(
        !hidden.contains("steps"),
        "spectrum -q drew a bar: {hidden:?}"
    );
}

#[test]
fn sixty_thousand_unknown_keys_give_a_bounded_report() {
    let dir = tempfile::tempdir().unwrap();
    let mut src = String::from("version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\n");
    for i in 0..60_000 {
        src.push_str(&format!("k{i} = 1\n"));
    }
    let desc = dir.path().join("keys.toml");
    std::fs::write(&desc, src).unwrap();
    let out = proctex()
        .arg("bake")
        .arg(&desc)
        .arg("-o")
        .arg(dir.path().join("x.png"))
        .assert()
        .code(2)
        .get_output()
        .clone();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("and 59950 more problem(s)"), "{err}");
    assert!(err.len() < 64 * 1024, "{} bytes of stderr", err.len());
    assert!(err.matches("unknown").count() <= 2 * 50, "{err}");
}

/// A PNG of `w x h` 16-bit RGBA whose data is a token: only the header is
/// real (16384 x 16384 needs 4 GiB to decode even at native depth).
fn png_header_only(w: u32, h: u32) -> Vec<u8> {
    fn crc32(data: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in data {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8; 4], data: &[u8]| {
        out.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend_from_slice(data);
        out.extend_from_slice(&body);
        out.extend(crc32(&body).to_be_bytes());
    };
    let mut ihdr = w.to_be_bytes().to_vec();
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([16, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    // zlib: a stored empty block (valid stream, no data).
    chunk(
        b"IDAT",
        &[
            0x78, 0x01, 0x01, 0x00, 0x00, 0xff, 0xff, 0x00, 0x00, 0x00, 0x01,
        ],
    );
    chunk(b"IEND", &[]);
    out
}

#[test]
fn a_decompression_bomb_is_exit_2_naming_the_file_and_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let bomb = dir.path().join("bomb.png");
    std::fs::write(&bomb, png_header_only(16384, 16384)).unwrap();
    proctex()
        .arg("resample")
        .arg(&bomb)
        .args(["--size", "8", "-o"])
        .arg(dir.path().join("out.png"))
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("bomb.png")
                .and(predicate::str::contains("memory limit"))
                .and(predicate::str::contains("PROCTEX_MAX_MEMORY")),
        );
    // The same file as an `image` node.
    let desc = dir.path().join("d.toml");
    std::fs::write(
        &desc,
        "version = 1\noutput = \"i\"\n[nodes.i]\ntype = \"image\"\npath = \"bomb.png\"\n",
    )
    .unwrap();
    proctex()
        .arg("bake")
        .arg(&desc)
        .args(["--size", "8", "-o"])
        .arg(dir.path().join("out.png"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("bomb.png").and(predicate::str::contains("memory limit")));
    // PROCTEX_MAX_MEMORY sets the budget: 1 KiB refuses even a small image.
    let small = dir.path().join("small.png");
    proctex()
        .args(["bake", "checker", "--size", "64", "-o"])
        .arg(&small)
        .assert()
        .success();
    proctex()
        .env("PROCTEX_MAX_MEMORY", "1K")
        .arg("resample")
        .arg(&small)
        .args(["--size", "8", "-o"])
        .arg(dir.path().join("out.png"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("1.0 KiB").and(predicate::str::contains("small.png")));
    assert_eq!(names(dir.path()), ["bomb.png", "d.toml", "small.png"]);
}

#[cfg(unix)]
#[test]
fn devices_are_refused_as_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let zero = dir.path().join("zero.png");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    proctex()
        .arg("resample")
        .arg(&zero)
        .args(["--size", "8", "-o"])
        .arg(dir.path().join("o.png"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("a device"));
    let toml = dir.path().join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &toml).unwrap();
    proctex()
        .arg("bake")
        .arg(&toml)
        .arg("-o")
        .arg(dir.path().join("o.png"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("a device"));
    // A scene whose OBJ names `mtllib /dev/zero` renders (materials are
    // not read); one whose mesh is a device is refused.
    std::fs::write(
        dir.path().join("m.obj"),
        "mtllib /dev/zero\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let scene = |file: &str| {
        format!(
            "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = 40\n[render]\nsize = [8, 8]\nspp = 1\n\
             [[light]]\ntype = \"point\"\nposition = [0, 2, 3]\nintensity = 20\n\
             [[object]]\nshape = {{ type = \"mesh\", file = \"{file}\" }}\nmaterial = {{ color = [1, 1, 1] }}\n"
        )
    };
    std::fs::write(dir.path().join("s.toml"), scene("m.obj")).unwrap();
    proctex()
        .arg("render")
        .arg(dir.path().join("s.toml"))
        .args(["-q", "-o"])
        .arg(dir.path().join("s.png"))
        .assert()
        .success();
    std::fs::write(dir.path().join("z.toml"), scene("/dev/zero")).unwrap();
    proctex()
        .arg("render")
        .arg(dir.path().join("z.toml"))
        .args(["-q", "-o"])
        .arg(dir.path().join("z.png"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("a device"));
}

#[test]
fn completions_and_man_pages_are_generated() {
    for shell in ["bash", "zsh", "fish"] {
        proctex()
            .args(["completions", shell])
            .assert()
            .success()
            .stdout(predicate::str::contains("proctex").and(predicate::str::contains("bake")));
    }
    proctex()
        .arg("man")
        .assert()
        .success()
        .stdout(predicate::str::contains(".TH proctex").and(predicate::str::contains("bake")));
    proctex().args(["man", "bake"]).assert().success().stdout(
        predicate::str::contains("output\\-name").or(predicate::str::contains("output-name")),
    );
    proctex()
        .args(["man", "bkae"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("did you mean 'bake'"));
}

#[test]
fn spectrum_accepts_description_files() {
    let dir = tempfile::tempdir().unwrap();
    let desc = dir.path().join("n.toml");
    std::fs::write(
        &desc,
        "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\nfrequency = 4\n",
    )
    .unwrap();
    proctex()
        .arg("spectrum")
        .arg(&desc)
        .arg("perlin")
        .args(["--size", "16", "-o"])
        .arg(dir.path().join("s.png"))
        .arg("--csv")
        .arg(dir.path().join("s.csv"))
        .assert()
        .success();
    let csv = std::fs::read_to_string(dir.path().join("s.csv")).unwrap();
    assert!(csv.contains("n.toml") && csv.contains("perlin"), "{csv}");
}
