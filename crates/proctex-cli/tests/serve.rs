//! `proctex serve` end to end on the real binary: exports downloaded over
//! HTTP equal the files `proctex bake` / `proctex normalmap` write, byte
//! for byte, and so does running the command line the page shows; bad
//! arguments fail with exit code 2.

mod common;

use common::proctex;
use predicates::prelude::*;
use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::Path;
use std::process::{Child, Stdio};

/// A running `proctex serve`, stopped (killed) when dropped.
struct Serve {
    child: Child,
    addr: SocketAddr,
}

impl Drop for Serve {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(args: &[&str], cwd: &Path) -> Serve {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_proctex"))
        .arg("serve")
        .args(args)
        .args(["--port", "0", "--threads", "2"])
        .current_dir(cwd)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no URL in {line:?}"));
    let addr: SocketAddr = url
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .parse()
        .unwrap();
    assert!(addr.ip().is_loopback(), "{line}");
    Serve { child, addr }
}

/// POSTs JSON; the status, the headers and the body.
fn post(s: &Serve, path: &str, body: &Value) -> (u16, String, Vec<u8>) {
    let body = body.to_string();
    let mut t = TcpStream::connect(s.addr).unwrap();
    let host = format!("127.0.0.1:{}", s.addr.port());
    write!(
        t,
        "POST {path} HTTP/1.1\r\nHost: {host}\r\nOrigin: http://{host}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut buf = Vec::new();
    t.read_to_end(&mut buf).unwrap();
    let end = buf.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&buf[..end]).into_owned();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    (status, head, buf[end + 4..].to_vec())
}

fn header<'a>(head: &'a str, name: &str) -> &'a str {
    head.lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case(name).then_some(v.trim())
        })
        .unwrap_or_else(|| panic!("no {name} in {head}"))
}

/// Splits a shown command line into arguments (it quotes with '...' only).
fn shell_words(cmd: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut any = false;
    for c in cmd.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                any = true;
            }
            ' ' if !quoted => {
                if any {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            c => {
                cur.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(cur);
    }
    out
}

/// Downloads an export, runs the equivalent `args`, and the command the
/// server names, and checks all three files are the same bytes.
fn check_export(s: &Serve, dir: &Path, body: Value, args: &[&str], out: &str) {
    let (status, head, bytes) = post(s, "/api/export", &body);
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&bytes));
    proctex()
        .current_dir(dir)
        .args(args)
        .arg("-q")
        .assert()
        .success();
    let baked = std::fs::read(dir.join(out)).unwrap();
    assert!(
        baked == bytes,
        "{args:?}: the download differs from the bake"
    );
    std::fs::remove_file(dir.join(out)).unwrap();
    let cmd = header(&head, "X-Proctex-Command");
    let words = shell_words(cmd);
    assert_eq!(words[0], "proctex");
    proctex()
        .current_dir(dir)
        .args(&words[1..])
        .assert()
        .success();
    let file = &words[words.iter().position(|w| w == "-o").unwrap() + 1];
    let again = std::fs::read(dir.join(file)).unwrap();
    assert!(
        again == bytes,
        "`{cmd}` writes other bytes than the download"
    );
    std::fs::remove_file(dir.join(file)).unwrap();
}

fn example(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../docs/examples")
            .join(name),
    )
    .unwrap()
}

#[test]
fn exports_equal_what_bake_writes_in_every_format() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let marble = example("marble.toml");
    let rock = example("rock-height.toml");
    std::fs::write(dir.join("marble.toml"), &marble).unwrap();
    std::fs::write(dir.join("rock.toml"), &rock).unwrap();

    let s = serve(&["marble.toml"], dir);
    let tex = |extra: Value| {
        let mut b = json!({"text": marble, "width": 96, "height": 64, "seed": 3});
        for (k, v) in extra.as_object().unwrap() {
            b[k] = v.clone();
        }
        b
    };
    check_export(
        &s,
        dir,
        tex(json!({"format": "png"})),
        &[
            "bake",
            "marble.toml",
            "-o",
            "a.png",
            "--size",
            "96x64",
            "--seed",
            "3",
        ],
        "a.png",
    );
    check_export(
        &s,
        dir,
        tex(json!({"format": "png", "depth": 16})),
        &[
            "bake",
            "marble.toml",
            "-o",
            "b.png",
            "--size",
            "96x64",
            "--seed",
            "3",
            "--depth",
            "16",
        ],
        "b.png",
    );
    check_export(
        &s,
        dir,
        tex(json!({"format": "exr"})),
        &[
            "bake",
            "marble.toml",
            "-o",
            "c.exr",
            "--size",
            "96x64",
            "--seed",
            "3",
        ],
        "c.exr",
    );
    check_export(
        &s,
        dir,
        tex(json!({"format": "npy", "output": "height"})),
        &[
            "bake",
            "marble.toml",
            "-o",
            "d.npy",
            "--size",
            "96x64",
            "--seed",
            "3",
            "--output-name",
            "height",
        ],
        "d.npy",
    );
    check_export(
        &s,
        dir,
        tex(json!({"format": "png", "scale": 2.5})),
        &[
            "bake",
            "marble.toml",
            "-o",
            "e.png",
            "--size",
            "96x64",
            "--seed",
            "3",
            "--scale",
            "2.5",
        ],
        "e.png",
    );
    drop(s);

    let s = serve(&["rock.toml"], dir);
    let tex = |extra: Value| {
        let mut b = json!({"text": rock, "width": 64, "height": 64});
        for (k, v) in extra.as_object().unwrap() {
            b[k] = v.clone();
        }
        b
    };
    // A scalar: 16-bit by default, 8-bit on request, tileable.
    check_export(
        &s,
        dir,
        tex(json!({"format": "png", "tileable": true})),
        &[
            "bake",
            "rock.toml",
            "-o",
            "f.png",
            "--size",
            "64",
            "--tileable",
        ],
        "f.png",
    );
    check_export(
        &s,
        dir,
        tex(json!({"format": "png", "depth": 8})),
        &[
            "bake",
            "rock.toml",
            "-o",
            "g.png",
            "--size",
            "64",
            "--depth",
            "8",
        ],
        "g.png",
    );
    // The normal map, as `proctex normalmap` writes it.
    check_export(
        &s,
        dir,
        tex(json!({"format": "png", "normal": {"strength": 0.15, "convention": "directx"}})),
        &[
            "normalmap",
            "rock.toml",
            "-o",
            "h.png",
            "--size",
            "64",
            "--strength",
            "0.15",
            "--convention",
            "directx",
        ],
        "h.png",
    );
    check_export(
        &s,
        dir,
        tex(json!({"format": "exr", "normal": {"height": "height"}})),
        &[
            "normalmap",
            "rock.toml",
            "-o",
            "i.exr",
            "--size",
            "64",
            "--output-name",
            "height",
        ],
        "i.exr",
    );
}

#[test]
fn a_preset_exports_like_the_preset_bake() {
    let d = tempfile::tempdir().unwrap();
    let s = serve(&["wood"], d.path());
    let wood = proctex_presets_source("wood");
    check_export(
        &s,
        d.path(),
        json!({"text": wood, "width": 80, "height": 80, "format": "png"}),
        &["bake", "wood", "-o", "w.png", "--size", "80"],
        "w.png",
    );
    // Nothing else was written in the folder.
    assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 0);
}

/// The preset's text as `proctex show` prints it.
fn proctex_presets_source(name: &str) -> String {
    let out = proctex().args(["show", name]).output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn description_errors_come_back_as_problems() {
    let d = tempfile::tempdir().unwrap();
    let s = serve(&["marble"], d.path());
    let text = proctex_presets_source("marble").replace("octaves", "octavs");
    let (status, _, body) = post(&s, "/api/export", &json!({"text": text, "format": "png"}));
    assert_eq!(status, 422);
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["problems"][0]["help"], "did you mean `octaves`?");
}

#[test]
fn bad_arguments_fail_with_a_message() {
    let d = tempfile::tempdir().unwrap();
    proctex()
        .current_dir(d.path())
        .args(["serve", "missing.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("'missing.toml' does not exist"))
        .stderr(predicate::str::contains("proctex show marble"));
    proctex()
        .args(["serve", "marbel"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("did you mean 'marble'"));
    proctex()
        .args(["serve", "--host", "example.com"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--host"));
    proctex()
        .args(["serve", "--time-limit", "0"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--time-limit"));
    // A port given explicitly must be free.
    let busy = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = busy.local_addr().unwrap().port().to_string();
    proctex()
        .args(["serve", "marble", "--port", &port])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("cannot listen on"));
    proctex()
        .args(["serve", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--open"))
        .stdout(predicate::str::contains("--port"));
}

/// Starts `proctex serve ARGS` with `env`, reads the URL line, stops it and
/// returns (stdout line, stderr).
fn start_and_stop(args: &[&str], env: &[(&str, &str)]) -> (String, String) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_proctex"));
    cmd.arg("serve")
        .args(args)
        .args(["--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    // The URL is printed once the server listens; give --open its moment.
    std::thread::sleep(std::time::Duration::from_millis(300));
    let _ = child.kill();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let _ = child.wait();
    (line, err)
}

#[test]
fn listening_beyond_loopback_warns() {
    let (line, err) = start_and_stop(&["marble", "--host", "0.0.0.0"], &[]);
    assert!(line.contains("http://127.0.0.1:"), "{line}");
    assert!(err.contains("warning: listening on 0.0.0.0:"), "{err}");
    assert!(err.contains("anyone who can reach this address"), "{err}");
    let (line, err) = start_and_stop(&["marble"], &[]);
    assert!(
        line.starts_with("proctex serve: http://127.0.0.1:"),
        "{line}"
    );
    assert!(!err.contains("warning"), "{err}");
}

#[cfg(all(unix, not(target_os = "macos")))]
#[test]
fn open_hands_the_url_to_the_system_browser() {
    use std::os::unix::fs::PermissionsExt;
    // A stand-in `xdg-open` that writes down what it was asked to open.
    let d = tempfile::tempdir().unwrap();
    let seen = d.path().join("opened");
    let fake = d.path().join("xdg-open");
    std::fs::write(
        &fake,
        format!("#!/bin/sh\nprintf '%s' \"$1\" > '{}'\n", seen.display()),
    )
    .unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let path = format!("{}:/usr/bin:/bin", d.path().display());
    let (line, err) = start_and_stop(&["marble", "--open"], &[("PATH", &path)]);
    let url = line.split_whitespace().nth(2).unwrap();
    assert!(url.starts_with("http://127.0.0.1:"), "{line}");
    assert!(!err.contains("warning"), "{err}");
    let mut opened = String::new();
    for _ in 0..50 {
        opened = std::fs::read_to_string(&seen).unwrap_or_default();
        if !opened.is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    assert_eq!(opened, url);
}

#[test]
fn a_browser_that_cannot_be_opened_is_a_warning() {
    let (line, err) = start_and_stop(&["marble", "--open"], &[("PATH", "/nonexistent")]);
    assert!(line.contains("http://127.0.0.1:"), "{line}");
    assert!(err.contains("warning: cannot open a browser"), "{err}");
}

#[test]
fn an_export_over_the_time_limit_is_cut_off() {
    let d = tempfile::tempdir().unwrap();
    // --time-limit 0.05: exports get 0.3 s; this would take minutes.
    let s = serve(&["marble", "--time-limit", "0.05"], d.path());
    let slow = "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"sparse\"\ndims = 3\ndensity = 300.0\nradius = 0.05\n";
    let (status, _, body) = post(
        &s,
        "/api/export",
        &json!({"text": slow, "width": 2048, "height": 2048, "format": "png"}),
    );
    assert_eq!(status, 422, "{}", String::from_utf8_lossy(&body));
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["timeout"], true);
    assert!(v["error"].as_str().unwrap().contains("cut off"));
}
