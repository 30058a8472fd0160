// End-to-end test of `hmps serve` in headless Chromium (SERVE.md §6, issue 12's acceptance
// list), driven by puppeteer-core against Debian's /usr/lib/chromium/chromium:
//
//   node tests/browser/e2e.mjs BUILD/hmps [--scene FILE] [--size WxH] [--screenshot FILE] [--keep]
//   node tests/browser/e2e.mjs BUILD/hmps --screenshot-only FILE [--scene FILE] [--size WxH]
//                                         [--screenshot-time SECONDS]
//
// The test starts `hmps serve SCENE --port 0 --test-hooks --size 640x360 --out TMP`, opens the
// URL it prints and checks, waiting on status values and on the frames' echoed input_seq
// (never on sleeps alone): (1) frames arrive, and a second client that never acknowledges gets
// max_in_flight frames and no more meanwhile; (2) a drag orbits the camera by 0.4 deg/px; (3) a
// click on the ImGui damping slider changes damping.mass, and Save outputs writes a
// summary.json with the edit; (4) a Shift-drag on the tip pulls the probe; (5) Record/Stop gives
// an mp4 the page downloads and ffprobe reads; (6) requests without the token, with a foreign
// Origin or Host, or for /download/../x are refused; (7) SIGINT ends the server with exit 0 and
// its outputs written. It prints the frame rate and the input-to-frame latency.
// --screenshot-only starts the scene, runs it to SECONDS of simulated time, pauses and writes a
// screenshot of the page (the README's picture), without the assertions.
//
// Exit 0 passed, 1 failed, 77 skipped (Chromium, node or tests/browser/node_modules missing:
// `scripts/setup --browser` installs them), which ctest reports as skipped.
import { spawn, execFileSync } from "node:child_process";
import crypto from "node:crypto";
import fs from "node:fs";
import http from "node:http";
import os from "node:os";
import path from "node:path";
import readline from "node:readline";
import { Failure, check, chromiumArguments, chromiumPath, puppeteerOrSkip, repository, sleep, waitFor } from "./support.mjs";

const name = "browser_e2e";

function parseArguments(argv) {
    const options = {
        hmps: null, scene: path.join(repository, "scenes", "cantilever.toml"), size: null,
        screenshot: null, screenshotOnly: false, screenshotTime: 1.0, keep: false,
    };
    const value = (index, flag) => {
        if (index + 1 >= argv.length) throw new Failure(`${flag} needs a value`);
        return argv[index + 1];
    };
    for (let i = 0; i < argv.length; i++) {
        const argument = argv[i];
        if (argument === "--scene") options.scene = value(i++, argument);
        else if (argument === "--size") options.size = value(i++, argument);
        else if (argument === "--screenshot") options.screenshot = value(i++, argument);
        else if (argument === "--screenshot-only") {
            options.screenshot = value(i++, argument);
            options.screenshotOnly = true;
        } else if (argument === "--screenshot-time") options.screenshotTime = Number(value(i++, argument));
        else if (argument === "--keep") options.keep = true;
        else if (!argument.startsWith("--") && options.hmps === null) options.hmps = argument;
        else throw new Failure(`unknown argument '${argument}'; allowed: HMPS --scene FILE --size WxH --screenshot FILE --screenshot-only FILE --screenshot-time S --keep`);
    }
    if (options.hmps === null) throw new Failure("usage: node e2e.mjs PATH/TO/hmps [options]");
    options.size = options.size || (options.screenshotOnly ? "1280x720" : "640x360");
    const size = /^(\d+)x(\d+)$/.exec(options.size);
    if (!size) throw new Failure(`--size ${options.size}: expected WxH, e.g. 640x360`);
    options.width = Number(size[1]);
    options.height = Number(size[2]);
    if (!(options.screenshotTime >= 0)) throw new Failure("--screenshot-time: a number of seconds >= 0");
    return options;
}


function percentile(values, fraction) {
    if (values.length === 0) return NaN;
    const sorted = [...values].sort((a, b) => a - b);
    return sorted[Math.min(sorted.length - 1, Math.floor(fraction * sorted.length))];
}

// The difference of two angles in degrees, in (-180, 180].
function angleDifference(to, from) {
    let difference = (to - from) % 360;
    if (difference > 180) difference -= 360;
    if (difference <= -180) difference += 360;
    return difference;
}

// --- the server ------------------------------------------------------------------------------

function startServer(options, outDirectory) {
    const args = ["serve", options.scene, "--port", "0", "--size", options.size, "--out", outDirectory];
    if (!options.screenshotOnly) args.splice(4, 0, "--test-hooks");
    console.log(`${name}: ${options.hmps} ${args.join(" ")}`);
    const child = spawn(options.hmps, args, {
        stdio: ["ignore", "pipe", "pipe"],
        env: { ...process.env, OMP_WAIT_POLICY: "passive" },
    });
    const server = { child, stdout: [], stderr: "", exit: null, url: null, token: null, port: null };
    server.exited = new Promise((resolve) => {
        child.on("exit", (code, signal) => {
            server.exit = { code, signal };
            resolve(server.exit);
        });
        child.on("error", (error) => {
            server.exit = { code: null, signal: null, error };
            resolve(server.exit);
        });
    });
    child.stderr.on("data", (data) => { server.stderr += data; });
    const lines = readline.createInterface({ input: child.stdout });
    server.firstLine = new Promise((resolve, reject) => {
        const timer = setTimeout(() => reject(new Failure("hmps serve printed no URL within 60 s")), 60000);
        lines.once("line", (line) => {
            clearTimeout(timer);
            resolve(line);
        });
        server.exited.then((exit) => {
            clearTimeout(timer);
            reject(new Failure(`hmps serve exited (${exit.error ? exit.error.message : `code ${exit.code}, signal ${exit.signal}`}) before printing its URL`));
        });
    });
    lines.on("line", (line) => server.stdout.push(line));
    return server;
}

async function readUrl(server) {
    const line = await server.firstLine;
    console.log(`${name}: server: ${line}`);
    // hmps serve: SCENE at http://127.0.0.1:P/?token=T (Ctrl-C to stop)
    const match = /^hmps serve: .+ at (http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]{32})) \(Ctrl-C to stop\)$/.exec(line);
    check(match, `the first line of hmps serve is not "hmps serve: SCENE at http://127.0.0.1:P/?token=T (Ctrl-C to stop)" with a 32-hex-digit token: '${line}'`);
    server.url = match[1];
    server.port = Number(match[2]);
    server.token = match[3];
}

// --- plain HTTP from node (the security checks) -------------------------------------------------

// GET path with headers; resolves {status, headers} for an answer or a 101 upgrade.
function get(port, requestPath, headers = {}) {
    return new Promise((resolve, reject) => {
        // A connection of its own for each request (agent: false): a refused upgrade may close it.
        const request = http.request({ host: "127.0.0.1", port, path: requestPath, method: "GET", headers, agent: false });
        request.setTimeout(10000, () => request.destroy(new Error(`GET ${requestPath}: no answer within 10 s`)));
        request.on("upgrade", (response, socket) => {
            socket.destroy();
            resolve({ status: response.statusCode, headers: response.headers });
        });
        request.on("response", (response) => {
            response.resume();
            response.on("end", () => resolve({ status: response.statusCode, headers: response.headers }));
        });
        request.on("error", (error) => reject(new Failure(`GET ${requestPath}: ${error.message}`)));
        request.end();
    });
}

function upgradeHeaders(origin, host) {
    const headers = {
        Connection: "Upgrade", Upgrade: "websocket", "Sec-WebSocket-Version": "13",
        "Sec-WebSocket-Key": crypto.randomBytes(16).toString("base64"),
        "Sec-WebSocket-Protocol": "hmps.v1",
    };
    if (origin) headers.Origin = origin;
    if (host) headers.Host = host;
    return headers;
}

// --- the page ----------------------------------------------------------------------------------

const pageState = (page) => page.evaluate(() => ({
    status: window.hmps.status, hello: window.hmps.hello, drawn: window.hmps.drawn,
    frames: window.hmps.frames, decodeErrors: window.hmps.decodeErrors,
    frameBytes: window.hmps.frameBytes, lastHeader: window.hmps.lastHeader,
    inputSeq: window.hmps.inputSeq, outputs: window.hmps.outputs, recorded: window.hmps.recorded,
    errors: window.hmps.errors,
}));

// The number of the frame on screen now: taken before an action, settle() then waits for a
// status that describes a later frame.
async function frameMark(page) {
    return page.evaluate(() => (window.hmps.lastHeader ? window.hmps.lastHeader.frame : -1));
}

// Waits for a status describing a frame drawn after `mark` (SERVE.md §6: widget rectangles and
// values only from a status newer than the last state change) and returns it.
async function settle(page, mark) {
    return waitFor(page, `a status describing a frame after frame ${mark}`,
        (m) => window.hmps.status && window.hmps.status.frame > m && window.hmps.status, mark, 10000);
}

// Where a frame pixel is on the page (CSS pixels of the viewport): the canvas keeps the
// frame's aspect, so one scale per axis.
async function canvasGeometry(page) {
    return page.evaluate(() => {
        const canvas = document.getElementById("view");
        const rect = canvas.getBoundingClientRect();
        return { left: rect.left, top: rect.top, sx: rect.width / canvas.width, sy: rect.height / canvas.height };
    });
}
const onPage = (geometry, x, y) => ({ x: geometry.left + x * geometry.sx, y: geometry.top + y * geometry.sy });

// Waits until the server applied every input batch sent so far (a drawn frame echoes a seq at
// least the last one sent) and returns that frame's header.
async function inputApplied(page, what) {
    const seq = await page.evaluate(() => window.hmps.inputSeq);
    return waitFor(page, `a frame that applied input batch ${seq} (${what})`,
        (k) => window.hmps.lastHeader && window.hmps.lastHeader.inputSeq >= k && window.hmps.lastHeader, seq);
}

async function statusFor(page, frame, what) {
    return waitFor(page, `a status for frame ${frame} or later (${what})`,
        (f) => window.hmps.status && window.hmps.status.frame >= f && window.hmps.status, frame);
}

async function setRunning(page, running, how) {
    const current = (await pageState(page)).status;
    if (current.running !== running) {
        if (how === "dom") await page.evaluate(() => document.getElementById("pause").click());
        else await page.click("#pause");
    }
    await waitFor(page, `status.running == ${running}`, (r) => window.hmps.status && window.hmps.status.running === r, running);
}

// The value the last edit of `key` has in summary.json: the last entry {key, value} of its edit
// log (the changes.jsonl objects), or a property named key.
function editedValue(json, key) {
    let found;
    const visit = (node) => {
        if (Array.isArray(node)) {
            node.forEach(visit);
        } else if (node && typeof node === "object") {
            if (node.key === key && node.value !== undefined) found = Number(node.value);
            else if (Object.prototype.hasOwnProperty.call(node, key)) found = Number(node[key]);
            Object.values(node).forEach(visit);
        }
    };
    visit(json);
    return found;
}

// --- the assertions ------------------------------------------------------------------------------

// A second WebSocket client (a viewer) that counts the frames it gets and never acknowledges.
async function connectStalledClient(server) {
    const { default: WebSocket } = await import("ws");
    const client = { frames: 0, hello: null };
    client.socket = new WebSocket(`ws://127.0.0.1:${server.port}/ws?token=${server.token}`, "hmps.v1",
        { origin: `http://127.0.0.1:${server.port}` });
    client.socket.on("message", (data, binary) => {
        if (binary) client.frames += 1;
        else if (JSON.parse(data.toString()).type === "hello") client.hello = JSON.parse(data.toString());
    });
    await new Promise((resolve, reject) => {
        client.socket.once("open", resolve);
        client.socket.once("error", (error) => reject(new Failure(`a second WebSocket client could not connect: ${error.message}`)));
    });
    return client;
}

async function framesArrive(page, server, options, figures) {
    const start = await waitFor(page, "the hello, a status and a first drawn frame",
        () => window.hmps.hello && window.hmps.status && window.hmps.drawn >= 1 && window.hmps.hello, undefined, 60000);
    check(start.role === "controller", `the first client's role is '${start.role}', expected 'controller'`);
    check(start.width === options.width && start.height === options.height,
        `hello announces ${start.width}x${start.height}, expected --size ${options.size}`);
    const canvasSize = await page.$eval("#view", (canvas) => [canvas.width, canvas.height]);
    check(canvasSize[0] === options.width && canvasSize[1] === options.height,
        `the canvas is ${canvasSize.join("x")}, expected ${options.size}`);
    check((await pageState(page)).status.running === false, "hmps serve should start paused");
    figures.mark = await frameMark(page);

    // (1) frames: the run going, frames counted over 3 s of wall time (the rate is printed),
    // while a second client that never acknowledges gets its max_in_flight frames and no more.
    await setRunning(page, true, "click");
    const stalled = await connectStalledClient(server);
    const before = await pageState(page);
    const t0 = Date.now();
    await sleep(3000);
    const after = await pageState(page);
    const seconds = (Date.now() - t0) / 1000;
    stalled.socket.terminate();
    check(stalled.hello && stalled.hello.role === "viewer", `the second client's hello: ${JSON.stringify(stalled.hello)}, expected role viewer`);
    check(stalled.frames === stalled.hello.max_in_flight,
        `a client that never acknowledges got ${stalled.frames} frames in 3 s, expected max_in_flight = ${stalled.hello.max_in_flight}`);
    figures.fps = (after.drawn - before.drawn) / seconds;
    figures.kbPerFrame = after.frameBytes / Math.max(after.frames, 1) / 1024;
    figures.statusFps = after.status.fps;
    figures.server = after.status;
    // The rate is a printed figure, never a pass/fail test (a shared machine); that frames keep
    // arriving while the run goes is the assertion.
    check(after.drawn - before.drawn >= 5, `only ${after.drawn - before.drawn} frames drawn in ${seconds.toFixed(1)} s while running`);
    check(after.decodeErrors === 0, `${after.decodeErrors} frames could not be decoded`);
    check(after.status.time > before.status.time, "simulated time did not advance while running");
    console.log(`${name}: (1) frames: ${after.drawn} drawn, ${figures.fps.toFixed(1)} frames/s over ${seconds.toFixed(1)} s, ${figures.kbPerFrame.toFixed(1)} KiB/frame, no decode errors; a stalled second client got ${stalled.frames} frames`);
    figures.mark = await frameMark(page);
    await setRunning(page, false, "click");
}

async function dragOrbitsCamera(page, options, figures) {
    const status = await settle(page, figures.mark);
    check(status.camera && typeof status.camera.azimuth === "number",
        `status has no camera.azimuth: ${JSON.stringify(status.camera)}`);
    // Start on the left, end short of the controls panel (its widgets are on the right).
    const widgetLefts = Object.values(status.widgets || {}).map((rect) => rect[0]);
    const panelLeft = Math.min(options.width, ...widgetLefts);
    const x0 = 0.12 * options.width, y = 0.55 * options.height;
    const steps = 20;
    const dx = Math.floor(Math.min(100, panelLeft - 20 - x0) / steps) * steps;
    check(dx >= 40, `no room for a 40 px drag left of the controls panel (it starts at x = ${panelLeft})`);
    const geometry = await canvasGeometry(page);
    const start = onPage(geometry, x0, y);
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    for (let i = 1; i <= steps; i++) {
        const point = onPage(geometry, x0 + (dx * i) / steps, y);
        await page.mouse.move(point.x, point.y);
    }
    await page.mouse.up();
    const header = await inputApplied(page, "the drag");
    const moved = await statusFor(page, header.frame, "the drag");
    const change = angleDifference(moved.camera.azimuth, status.camera.azimuth);
    const expected = -0.4 * dx;
    figures.dragDegrees = change;
    console.log(`${name}: (2) drag ${dx} px: azimuth ${status.camera.azimuth.toFixed(2)} -> ${moved.camera.azimuth.toFixed(2)} deg (${change.toFixed(2)}, expected ${expected.toFixed(1)} +- 10 %)`);
    check(Math.abs(change - expected) <= 0.1 * Math.abs(expected),
        `a ${dx} px drag changed the azimuth by ${change.toFixed(2)} deg, expected ${expected.toFixed(1)} deg +- 10 % (0.4 deg/px)`);
    check(Math.abs(angleDifference(moved.camera.elevation, status.camera.elevation)) < 1,
        `a horizontal drag changed the elevation: ${status.camera.elevation} -> ${moved.camera.elevation}`);
    figures.mark = header.frame - 1;
}

async function sliderEditsParameter(page, options, outDirectory, figures) {
    const key = "damping.mass";
    const status = await settle(page, figures.mark);
    const rect = status.widgets && status.widgets[key];
    check(Array.isArray(rect) && rect.length === 4,
        `status.widgets has no '${key}' rectangle (widgets: ${Object.keys(status.widgets || {}).join(", ") || "none"}; is --test-hooks on?)`);
    check(status.parameters && typeof status.parameters[key] === "number",
        `status.parameters has no number '${key}': ${JSON.stringify(status.parameters)}`);
    const before = status.parameters[key];
    const geometry = await canvasGeometry(page);
    const mark = await frameMark(page);
    const point = onPage(geometry, rect[0] + 0.75 * (rect[2] - rect[0]), (rect[1] + rect[3]) / 2);
    await page.mouse.click(point.x, point.y);
    const changed = await waitFor(page, `status.parameters['${key}'] to change from ${before}`,
        ([k, old]) => window.hmps.status.parameters[k] !== old && window.hmps.status, [key, before]);
    const after = changed.parameters[key];
    figures.slider = `${before} -> ${after}`;
    const entry = (await pageState(page)).hello.parameters?.find?.((p) => p.key === key);
    if (entry && Number.isFinite(entry.min) && Number.isFinite(entry.max) && !entry.logarithmic) {
        const fraction = (after - entry.min) / (entry.max - entry.min);
        console.log(`${name}: (3) slider click at 75 %: ${key} ${before} -> ${after} (${(100 * fraction).toFixed(0)} % of ${entry.min}..${entry.max})`);
        check(fraction > 0.6 && fraction < 0.9, `a click at 75 % of the ${key} slider set ${after}, ${(100 * fraction).toFixed(0)} % of its range ${entry.min}..${entry.max}`);
    } else {
        console.log(`${name}: (3) slider click at 75 %: ${key} ${before} -> ${after}`);
    }
    check(Math.abs(angleDifference(changed.camera.azimuth, status.camera.azimuth)) < 0.01,
        "the click on the slider also moved the camera (the press should belong to ImGui)");

    const settled = await settle(page, mark);
    const save = settled.widgets && settled.widgets.save_outputs;
    check(Array.isArray(save) && save.length === 4, "status.widgets has no 'save_outputs' rectangle");
    const button = onPage(geometry, (save[0] + save[2]) / 2, (save[1] + save[3]) / 2);
    await page.mouse.click(button.x, button.y);
    await waitFor(page, "an outputs message listing summary.json",
        () => window.hmps.outputs.some((file) => file.name === "summary.json"));
    const summaryPath = path.join(outDirectory, "summary.json");
    check(fs.existsSync(summaryPath), `Save outputs listed summary.json but ${summaryPath} does not exist`);
    const summary = JSON.parse(fs.readFileSync(summaryPath, "utf8"));
    const saved = editedValue(summary, key);
    check(saved !== undefined, `summary.json does not list the edit of ${key}: ${JSON.stringify(summary).slice(0, 400)}`);
    // The log keeps the panel's text of the value, the status the number: equal to its digits.
    check(Math.abs(saved - after) <= 0.005 * Math.max(1, Math.abs(after)),
        `summary.json lists ${key} = ${saved}, the page showed ${after}`);
    console.log(`${name}: (3) Save outputs: summary.json lists ${key} = ${saved}`);
}

async function grabPullsTip(page, options, figures) {
    // From t = 0 the cantilever's tip rises for its first half period (4.83 s, scene file):
    // pulling it down makes a displacement free motion cannot.
    const mark = await frameMark(page);
    await page.evaluate(() => window.hmps.command("reset"));
    await waitFor(page, "status.step == 0 after reset", () => window.hmps.status.step === 0 && window.hmps.status.running === false);
    const status = await settle(page, mark);
    check(Array.isArray(status.probe_pixel) && status.probe_pixel.length === 2,
        `status has no probe_pixel: ${JSON.stringify(status.probe_pixel)}`);
    check(status.probe && typeof status.probe.uz === "number", `status has no probe.uz: ${JSON.stringify(status.probe)}`);
    const before = status.probe.uz;
    const geometry = await canvasGeometry(page);
    const pull = Math.min(80, options.height - 1 - status.probe_pixel[1] - 4);
    check(pull >= 40, `the probe pixel ${status.probe_pixel} is too near the bottom edge to drag 40 px down`);
    // The tip is on the plate's free edge, so the ray through its pixel may just miss the
    // surface: then the press grabs nothing and the next try goes 4 px to a side.
    await page.keyboard.down("Shift");
    let grabbedAt = null;
    for (const [ox, oy] of [[0, 0], [-4, 0], [4, 0], [0, -4], [0, 4], [-4, -4], [4, -4], [-4, 4], [4, 4]]) {
        const at = onPage(geometry, status.probe_pixel[0] + ox, status.probe_pixel[1] + oy);
        await page.mouse.move(at.x, at.y);
        await page.mouse.down();
        const pressed = await inputApplied(page, "the Shift-press on the tip");
        const after = await statusFor(page, pressed.frame, "the Shift-press on the tip");
        if (after.grab && after.grab.active) {
            grabbedAt = { at, offset: [ox, oy] };
            break;
        }
        await page.mouse.up();
        await inputApplied(page, "the release of a press that grabbed nothing");
    }
    check(grabbedAt, `a Shift-press on the tip's pixel ${status.probe_pixel} (and 4 px around it) grabbed nothing (status.grab stayed inactive)`);
    const tip = grabbedAt.at;
    await page.mouse.move(tip.x, tip.y + pull * geometry.sy, { steps: 8 });
    await inputApplied(page, "the grab");
    await waitFor(page, "status.grab.active while held", () => window.hmps.status.grab && window.hmps.status.grab.active);
    // A DOM click: the mouse stays where it holds the grab.
    await setRunning(page, true, "dom");
    const pulled = await waitFor(page, `status.probe.uz below ${before} - 5 mm while held`,
        (limit) => window.hmps.status.probe.uz < limit && window.hmps.status, before - 0.005, 20000);
    figures.grab = `uz ${before.toExponential(2)} -> ${pulled.probe.uz.toExponential(2)} m at t = ${pulled.time.toFixed(2)} s`;
    console.log(`${name}: (4) Shift-drag ${pull} px down from the tip pixel ${status.probe_pixel} (press offset ${grabbedAt.offset}): ${figures.grab}`);
    check(pulled.time < 4.5, `the tip went down only at t = ${pulled.time} s, when free motion does too (half period 4.83 s)`);
    await page.mouse.up();
    await page.keyboard.up("Shift");
    await waitFor(page, "status.grab.active false after the release", () => window.hmps.status.grab && !window.hmps.status.grab.active);
    await setRunning(page, false, "dom");
}

async function recordingDownloads(page, options, downloadDirectory, figures) {
    const movie = "recording-001.mp4";
    await setRunning(page, true, "click");
    await page.click("#record");
    await waitFor(page, "status.recording.active", () => window.hmps.status.recording && window.hmps.status.recording.active);
    await waitFor(page, "2 s of movie recorded", () => window.hmps.status.recording.seconds >= 2, undefined, 30000);
    figures.stopRetries = 0;
    await page.click("#record");
    try {
        await waitFor(page, "status.recording.active false", () => !window.hmps.status.recording.active, undefined, 5000);
    } catch (error) {
        figures.stopRetries = 1;
        await page.click("#record");
    }
    await waitFor(page, `a recorded message or an outputs entry for ${movie}`,
        (file) => window.hmps.recorded.includes(file) || window.hmps.outputs.some((f) => f.name === file), movie, 30000);
    await waitFor(page, `a download link for ${movie}`,
        (file) => document.querySelector(`#downloads a[href="/download/${file}"]`), movie);
    await setRunning(page, false, "click");
    const link = await page.$eval(`#downloads a[href="/download/${movie}"]`, (a) => ({ href: a.href, download: a.download }));
    check(link.download === movie, `the download link's download attribute is '${link.download}', expected '${movie}'`);
    const fetched = await page.evaluate(async (href) => {
        const response = await fetch(href);
        const bytes = new Uint8Array(await response.arrayBuffer());
        let binary = "";
        for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
        return { status: response.status, type: response.headers.get("content-type"),
                 disposition: response.headers.get("content-disposition"), base64: btoa(binary) };
    }, link.href);
    check(fetched.status === 200, `fetch ${link.href} from the page: ${fetched.status}, expected 200`);
    const bytes = Buffer.from(fetched.base64, "base64");
    check(bytes.length > 8 && bytes.subarray(4, 8).toString("latin1") === "ftyp",
        `the downloaded ${movie} (${bytes.length} bytes) has no 'ftyp' at bytes 4-7`);
    const file = path.join(downloadDirectory, movie);
    fs.writeFileSync(file, bytes);
    let probe;
    try {
        probe = execFileSync("ffprobe", ["-v", "error", "-select_streams", "v:0", "-count_frames", "-show_entries",
            "stream=codec_name,width,height,nb_read_frames", "-of", "csv=p=0", file], { encoding: "utf8" }).trim();
    } catch (error) {
        throw new Failure(`ffprobe cannot read the downloaded ${movie}: ${error.message}`);
    }
    const [codec, width, height, frames] = probe.split(",");
    figures.movie = probe;
    console.log(`${name}: (5) ${movie}: ${bytes.length} bytes, ${fetched.type}, ffprobe ${probe}, stop retries ${figures.stopRetries}`);
    check(codec === "h264" && Number(width) === options.width && Number(height) === options.height,
        `ffprobe says ${probe}, expected h264,${options.width},${options.height},...`);
    check(Number(frames) >= 10, `the 2 s movie has ${frames} frames, expected >= 10`);
}

async function requestsRefused(server) {
    const { port, token } = server;
    const origin = `http://127.0.0.1:${port}`;
    const wrongToken = crypto.randomBytes(16).toString("hex");
    const expect = async (what, requestPath, headers, allowed) => {
        const answer = await get(port, requestPath, headers);
        check(allowed.includes(answer.status), `${what}: GET ${requestPath} answered ${answer.status}, expected ${allowed.join(" or ")}`);
        return answer;
    };
    await expect("WebSocket without the token", "/ws", upgradeHeaders(origin), [403]);
    await expect("WebSocket with a wrong token", `/ws?token=${wrongToken}`, upgradeHeaders(origin), [403]);
    await expect("WebSocket from a foreign Origin", `/ws?token=${token}`, upgradeHeaders("http://evil.example"), [403]);
    await expect("WebSocket with a foreign Host (DNS rebinding)", `/ws?token=${token}`,
        upgradeHeaders(`http://evil.example:${port}`, `evil.example:${port}`), [403]);
    // The control: with the token and the page's own Origin the same upgrade succeeds.
    await expect("WebSocket with the token and the page's Origin", `/ws?token=${token}`, upgradeHeaders(origin), [101]);
    await expect("download without the token", "/download/recording-001.mp4", {}, [403]);
    await expect("download with the token", `/download/recording-001.mp4?token=${token}`, {}, [200]);
    await expect("download of ../x", `/download/../x?token=${token}`, {}, [403, 404]);
    await expect("download of ..%2Fx", `/download/..%2Fx?token=${token}`, {}, [403, 404]);
    await expect("download of ..%2F..%2Fetc%2Fpasswd", `/download/..%2F..%2Fetc%2Fpasswd?token=${token}`, {}, [403, 404]);
    const script = await expect("the script", "/app.js", {}, [200]);
    const policy = script.headers["content-security-policy"] || "";
    check(policy.includes("script-src 'self'") && policy.includes("default-src 'none'"),
        `/app.js has Content-Security-Policy '${policy}'`);
    check(script.headers["x-content-type-options"] === "nosniff", "/app.js has no X-Content-Type-Options: nosniff");
    console.log(`${name}: (6) refused: no token 403, wrong token 403, foreign Origin 403, foreign Host 403, download without token 403, traversal 404/403; the token and own Origin 101; CSP and nosniff sent`);
}

async function interruptWritesOutputs(server, outDirectory) {
    const summaryPath = path.join(outDirectory, "summary.json");
    fs.rmSync(summaryPath, { force: true }); // written again at the end of the run
    server.child.kill("SIGINT");
    const exit = await Promise.race([server.exited, sleep(30000).then(() => null)]);
    check(exit !== null, "hmps serve did not exit within 30 s of SIGINT");
    check(exit.code === 0, `hmps serve exited with code ${exit.code} (signal ${exit.signal}) after SIGINT, expected 0`);
    check(fs.existsSync(summaryPath), `no ${summaryPath} after SIGINT`);
    const summary = JSON.parse(fs.readFileSync(summaryPath, "utf8"));
    console.log(`${name}: (7) SIGINT: exit 0, summary.json written (status '${summary.status}', time ${summary.time_reached})`);
}

async function screenshotOnly(page, server, options) {
    await waitFor(page, "the hello and a first drawn frame", () => window.hmps.hello && window.hmps.drawn >= 1, undefined, 60000);
    if (options.screenshotTime > 0) {
        await setRunning(page, true, "click");
        await waitFor(page, `simulated time ${options.screenshotTime} s`, (t) => window.hmps.status.time >= t,
            options.screenshotTime, 600000);
        await setRunning(page, false, "click");
    }
    try {
        await waitFor(page, "a still frame", () => window.hmps.lastHeader && (window.hmps.lastHeader.flags & 1) !== 0, undefined, 10000);
    } catch (error) {
        console.log(`${name}: no still frame within 10 s; the screenshot shows the last frame`);
    }
    await page.screenshot({ path: options.screenshot });
    console.log(`${name}: screenshot ${options.screenshot}`);
}

// --- main ----------------------------------------------------------------------------------------

async function main() {
    let options;
    try {
        options = parseArguments(process.argv.slice(2));
    } catch (error) {
        console.error(`${name}: ${error.message}`);
        return 2;
    }
    const puppeteer = await puppeteerOrSkip(name, ["puppeteer-core", "ws"]);
    if (!fs.existsSync(options.hmps)) {
        console.error(`${name}: FAILED: no hmps executable at ${options.hmps} (build it first)`);
        return 1;
    }

    const work = fs.mkdtempSync(path.join(os.tmpdir(), "hmps-e2e-"));
    const outDirectory = path.join(work, "out");
    const downloadDirectory = path.join(work, "downloaded");
    fs.mkdirSync(downloadDirectory);
    const server = startServer(options, outDirectory);
    // Ends the server and the test before ctest's TIMEOUT (120 s) would end only this
    // process and leave the server running (the screenshot-only mode may run long scenes).
    const watchdogSeconds = options.screenshotOnly ? 900 : 110;
    const watchdog = setTimeout(() => {
        console.error(`${name}: FAILED: not finished after ${watchdogSeconds} s`);
        if (server.stderr) console.error(`${name}: the server's stderr:\n${server.stderr.slice(-4000)}`);
        server.child.kill("SIGKILL");
        process.exit(1);
    }, watchdogSeconds * 1000);
    let browser = null;
    let passed = false;
    const pageErrors = [];
    const figures = {};
    try {
        await readUrl(server);
        browser = await puppeteer.launch({
            executablePath: chromiumPath, headless: true, args: chromiumArguments,
        });
        const page = await browser.newPage();
        page.on("pageerror", (error) => pageErrors.push(error.message));
        const viewport = options.screenshotOnly ? { width: options.width + 40, height: options.height + 120 } : { width: 1000, height: 720 };
        await page.setViewport(viewport);
        await page.goto(server.url, { waitUntil: "load" });
        check(page.url() === `http://127.0.0.1:${server.port}/`,
            `the token URL should set the cookie and redirect to /, the page is at ${page.url()}`);
        if (options.screenshotOnly) {
            await screenshotOnly(page, server, options);
        } else {
            await framesArrive(page, server, options, figures);
            await dragOrbitsCamera(page, options, figures);
            await sliderEditsParameter(page, options, outDirectory, figures);
            await grabPullsTip(page, options, figures);
            await recordingDownloads(page, options, downloadDirectory, figures);
            await requestsRefused(server);
            const latencies = await page.evaluate(() => window.hmps.latencies);
            figures.latency = { median: percentile(latencies, 0.5), p95: percentile(latencies, 0.95), count: latencies.length };
            if (options.screenshot) {
                await page.screenshot({ path: options.screenshot });
                console.log(`${name}: screenshot ${options.screenshot}`);
            }
            check(pageErrors.length === 0, `errors thrown in the page: ${pageErrors.join("; ")}`);
        }
        await interruptWritesOutputs(server, outDirectory);
        passed = true;
    } catch (error) {
        console.error(`${name}: FAILED: ${error instanceof Failure ? error.message : error.stack}`);
        if (pageErrors.length > 0) console.error(`${name}: errors thrown in the page: ${pageErrors.join("; ")}`);
        if (server.stdout.length > 0) console.error(`${name}: the server's stdout:\n${server.stdout.join("\n").slice(-2000)}`);
        if (server.stderr) console.error(`${name}: the server's stderr:\n${server.stderr.slice(-4000)}`);
    } finally {
        if (browser) await browser.close().catch(() => {});
        if (server.exit === null) {
            server.child.kill("SIGKILL");
            await server.exited;
        }
    }
    clearTimeout(watchdog);
    if (passed && !options.screenshotOnly) {
        const l = figures.latency;
        console.log(`${name}: figures: ${figures.fps.toFixed(1)} frames/s in the page at ${options.size} (server status fps ${figures.statusFps}), ` +
            `${figures.kbPerFrame.toFixed(1)} KiB/frame, input->frame latency median ${l.median.toFixed(1)} ms, p95 ${l.p95.toFixed(1)} ms over ${l.count} batches, ` +
            `movie ${figures.movie}, stop retries ${figures.stopRetries}`);
        const s = figures.server, lat = s.input_latency_ms || {};
        console.log(`${name}: figures at the server while running: draw ${s.draw_ms} ms, encode ${s.encode_ms} ms, ` +
            `input->frame median ${lat.median} ms, p95 ${lat.p95} ms over ${lat.count} batches`);
    }
    if (passed && !options.keep) fs.rmSync(work, { recursive: true, force: true });
    else console.log(`${name}: files kept in ${work}`);
    console.log(`${name}: ${passed ? "PASSED" : "FAILED"}`);
    return passed ? 0 : 1;
}

process.exit(await main());
