// The page of `hmps serve` (assets/web/) in headless Chromium against a fake server written
// here, which speaks the protocol of SERVE.md §4.3 and records what the page sends. It checks
// the page's own logic without the simulator: frames drawn and acknowledged one decode at a
// time (a bad frame still acknowledged), CSS pixels scaled to frame pixels, moves coalesced
// while presses, releases, wheel and keys keep their order, the key table and characters,
// modifiers and buttons, input latency from the echoed input_seq, the status bar's commands,
// download links, errors, the viewer role, and reconnecting. The page is served with the real
// server's Content-Security-Policy, so inline script or style would fail here.
//
//   node tests/browser/page.mjs
//
// Exit 0 passed, 1 failed, 77 skipped (Chromium or tests/browser/node_modules missing).
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { Failure, check, chromiumArguments, chromiumPath, puppeteerOrSkip, repository, sleep, waitFor } from "./support.mjs";

const name = "browser_page";
const puppeteer = await puppeteerOrSkip(name, ["puppeteer-core", "ws"]);
const { WebSocketServer } = await import("ws");

const TOKEN = "0123456789abcdef0123456789abcdef";
const POLICY = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob:; " +
    "connect-src 'self'; frame-ancestors 'none'";
// Larger than the viewport, so the canvas is drawn smaller than the frame and the page must
// scale CSS pixels to frame pixels.
const WIDTH = 1600, HEIGHT = 900;

function jpeg(colour) {
    return execFileSync("ffmpeg", ["-v", "error", "-f", "lavfi", "-i", `color=c=${colour}:s=${WIDTH}x${HEIGHT}`,
        "-frames:v", "1", "-f", "mjpeg", "pipe:1"]);
}

function frameMessage(frame, inputSeq, jpegBytes, flags = 0) {
    const header = Buffer.alloc(32);
    header.writeUInt32LE(0x46504d48, 0);
    header.writeUInt16LE(1, 4);
    header.writeUInt16LE(32, 6);
    header.writeUInt32LE(frame, 8);
    header.writeUInt16LE(WIDTH, 12);
    header.writeUInt16LE(HEIGHT, 14);
    header.writeUInt32LE(inputSeq, 16);
    header.writeUInt32LE(flags, 20);
    header.writeDoubleLE(frame / 30, 24);
    return Buffer.concat([header, jpegBytes]);
}

const hello = (role) => JSON.stringify({
    type: "hello", protocol: 1, role, scene: "fake", masters: 4, dt: 0.01, end_time: 1, width: WIDTH,
    height: HEIGHT, max_in_flight: 2, limits: {}, parameters: [],
});
const status = (fields) => JSON.stringify({
    type: "status", frame: 0, time: 0, step: 0, running: false, speed: 1, achieved_speed: 0,
    recording: { active: false, frames: 0, seconds: 0 }, grab: { active: false, masters: [] }, ...fields,
});

// --- the fake server ---------------------------------------------------------------------------

const assets = {
    "/": ["text/html", "index.html"], "/app.js": ["text/javascript", "app.js"], "/app.css": ["text/css", "app.css"],
};
const fake = { connections: [], received: [], role: "controller" };

const server = http.createServer((request, response) => {
    const url = new URL(request.url, "http://127.0.0.1");
    const headers = { "Content-Security-Policy": POLICY, "X-Content-Type-Options": "nosniff", "Cache-Control": "no-store" };
    if (url.pathname === "/" && url.searchParams.get("token") === TOKEN) {
        response.writeHead(303, { ...headers, Location: "/", "Set-Cookie": `hmps_token=${TOKEN}; HttpOnly; SameSite=Strict; Path=/` });
        response.end();
    } else if (assets[url.pathname]) {
        const [type, file] = assets[url.pathname];
        response.writeHead(200, { ...headers, "Content-Type": type });
        response.end(fs.readFileSync(path.join(repository, "assets", "web", file)));
    } else {
        response.writeHead(404, headers);
        response.end();
    }
});
const sockets = new WebSocketServer({ noServer: true, handleProtocols: (protocols) => (protocols.has("hmps.v1") ? "hmps.v1" : false) });
server.on("upgrade", (request, socket, head) => {
    if (request.url !== "/ws" || !(request.headers.cookie || "").includes(`hmps_token=${TOKEN}`)) {
        socket.end("HTTP/1.1 403 Forbidden\r\n\r\n");
        return;
    }
    sockets.handleUpgrade(request, socket, head, (ws) => {
        const connection = { ws, messages: [] };
        fake.connections.push(connection);
        ws.on("message", (data, binary) => {
            check(!binary, "the page sent a binary message");
            const message = JSON.parse(data.toString());
            connection.messages.push(message);
            fake.received.push(message);
        });
        ws.send(hello(fake.role));
        ws.send(status({}));
    });
});
await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
const port = server.address().port;

const current = () => fake.connections[fake.connections.length - 1];
async function until(what, condition, timeout = 10000) {
    const end = Date.now() + timeout;
    for (;;) {
        const value = condition();
        if (value) return value;
        if (Date.now() > end) throw new Failure(`timed out after ${timeout / 1000} s waiting for ${what}; the page sent: ${JSON.stringify(fake.received.slice(-12))}`);
        await sleep(20);
    }
}
const messagesOf = (type) => current().messages.filter((m) => m.type === type);
const inputEvents = () => messagesOf("input").flatMap((m) => m.events);

// --- the checks -----------------------------------------------------------------------------------

async function run(page) {
    const red = jpeg("red"), blue = jpeg("blue"), green = jpeg("green");
    const consoleProblems = [];
    page.on("console", (message) => {
        if (/Content.Security.Policy|Refused to/i.test(message.text())) consoleProblems.push(message.text());
    });
    const pageErrors = [];
    page.on("pageerror", (error) => pageErrors.push(error.message));
    await page.setViewport({ width: 900, height: 700 });
    await page.goto(`http://127.0.0.1:${port}/?token=${TOKEN}`, { waitUntil: "load" });
    await waitFor(page, "the hello", () => window.hmps.hello && window.hmps.connection === "open");
    check(fake.connections.length === 1, `${fake.connections.length} connections, expected 1`);
    check(current().ws.protocol === "hmps.v1", `subprotocol '${current().ws.protocol}', expected hmps.v1`);
    const size = await page.$eval("#view", (canvas) => [canvas.width, canvas.height]);
    check(size[0] === WIDTH && size[1] === HEIGHT, `the canvas is ${size} after the hello, expected ${WIDTH}x${HEIGHT}`);

    // Frames: drawn, then acknowledged; a newer frame replaces one waiting.
    current().ws.send(frameMessage(1, 0, red));
    await until("the ack of frame 1", () => messagesOf("ack").some((m) => m.frame === 1));
    const pixel = () => page.evaluate(() => Array.from(document.getElementById("view").getContext("2d").getImageData(800, 450, 1, 1).data));
    const redPixel = await pixel();
    check(redPixel[0] > 200 && redPixel[2] < 60, `after frame 1 (red) the canvas centre is ${redPixel}`);
    for (let frame = 2; frame <= 6; frame++) current().ws.send(frameMessage(frame, 0, frame === 6 ? blue : green));
    await until("the ack of frame 6", () => messagesOf("ack").some((m) => m.frame === 6));
    const acks = messagesOf("ack").map((m) => m.frame);
    const drawn = await page.evaluate(() => window.hmps.drawn);
    check(acks.every((frame, i) => i === 0 || frame > acks[i - 1]), `acks not increasing: ${acks}`);
    check(acks.length === drawn, `${acks.length} acks for ${drawn} frames drawn`);
    check(drawn < 6, `all 6 frames sent at once were decoded (${drawn}): a waiting frame should give way to a newer one`);
    const bluePixel = await pixel();
    check(bluePixel[2] > 200 && bluePixel[0] < 60, `after frame 6 (blue) the canvas centre is ${bluePixel}`);
    console.log(`${name}: frames 1-6 sent at once after the first: ${drawn} drawn, acks ${acks}`);

    // A bad JPEG is counted and still acknowledged (or the server's window would stay full);
    // a message that is not a frame is counted and not acknowledged.
    current().ws.send(frameMessage(7, 0, Buffer.from("not a jpeg")));
    await until("the ack of the bad frame 7", () => messagesOf("ack").some((m) => m.frame === 7));
    current().ws.send(Buffer.from("HMPX and more than thirty-two bytes of nothing"));
    await waitFor(page, "two decode errors", () => window.hmps.decodeErrors === 2);

    // Input: scaled to frame pixels, moves coalesced, a press flushes the move before it.
    const rect = await page.$eval("#view", (canvas) => {
        const r = canvas.getBoundingClientRect();
        return { left: r.left, top: r.top, width: r.width, height: r.height };
    });
    check(rect.width < WIDTH && Math.abs(rect.width / rect.height - WIDTH / HEIGHT) < 0.01,
        `the canvas is drawn ${rect.width}x${rect.height} CSS px: expected smaller than the frame, at its aspect`);
    const scale = WIDTH / rect.width;
    const at = (fx, fy) => ({ x: rect.left + fx / scale, y: rect.top + fy / scale });
    const near = (event, fx, fy) => Math.abs(event.x - fx) <= scale && Math.abs(event.y - fy) <= scale;
    let point = at(400, 300);
    await page.mouse.move(point.x, point.y);
    await until("a first move", () => inputEvents().some((e) => e.e === "move"));
    // 30 moves, a press and a release in one task (faster than an animation frame).
    const batchesBefore = messagesOf("input").length;
    await page.evaluate((points) => {
        const canvas = document.getElementById("view");
        const pointer = (type, p, buttons) => canvas.dispatchEvent(new PointerEvent(type, {
            clientX: p.x, clientY: p.y, pointerId: 1, button: type === "pointermove" ? -1 : 0, buttons, bubbles: true,
        }));
        for (const p of points) pointer("pointermove", p, 0);
        pointer("pointerdown", points.at(-1), 1);
        pointer("pointerup", points.at(-1), 0);
    }, Array.from({ length: 30 }, (_, i) => at(410 + 10 * i, 305 + 5 * i)));
    await until("the release", () => inputEvents().some((e) => e.e === "up"));
    const batches = messagesOf("input");
    const events = batches.slice(batchesBefore).flatMap((m) => m.events);
    const moves = events.filter((e) => e.e === "move");
    const downAt = events.findIndex((e) => e.e === "down");
    check(moves.length <= 2, `30 moves in one task arrived as ${moves.length} moves: not coalesced`);
    check(downAt > 0 && events[downAt - 1].e === "move" && near(events[downAt - 1], 700, 450),
        `the press should follow a move to its own point (700, 450): ${JSON.stringify(events.slice(Math.max(0, downAt - 2), downAt + 2))}`);
    const down = events[downAt], up = events.find((e) => e.e === "up");
    check(near(down, 700, 450) && down.b === 0 && down.m === 0, `the press: ${JSON.stringify(down)}, expected left at (700, 450)`);
    check(up.b === 0 && events.indexOf(up) > downAt, `the release: ${JSON.stringify(up)}`);
    check(batches.every((m, i) => i === 0 || m.seq === batches[i - 1].seq + 1), `input seq not consecutive: ${batches.map((m) => m.seq)}`);
    check(batches.every((m) => m.events.length >= 1 && m.events.length <= 256), "an input batch with no events or more than 256");
    console.log(`${name}: 30 moves and a click: ${moves.length} moves in ${batches.length - batchesBefore} batches, the press at (${down.x.toFixed(1)}, ${down.y.toFixed(1)})`);

    // A captured pointer dragged out of the canvas stays inside the frame.
    await page.mouse.down();
    await page.mouse.move(rect.left - 50, rect.top + rect.height + 50);
    await page.mouse.up();
    await until("the release outside", () => inputEvents().filter((e) => e.e === "up").length === 2);
    const outside = inputEvents().filter((e) => e.e === "up")[1];
    check(outside.x >= 0 && outside.x < WIDTH && outside.y >= 0 && outside.y < HEIGHT && outside.x < 1 && outside.y > HEIGHT - 2,
        `a release outside the canvas should clamp to the frame's corner: ${JSON.stringify(outside)}`);

    // Buttons: right 1, middle 2 (ImGui's numbers); Shift sets m bit 1; no context menu.
    point = at(800, 450);
    await page.mouse.move(point.x, point.y);
    const mark = inputEvents().length;
    await page.keyboard.down("Shift");
    await page.mouse.down({ button: "right" });
    await page.mouse.up({ button: "right" });
    await page.keyboard.up("Shift");
    await page.mouse.down({ button: "middle" });
    await page.mouse.up({ button: "middle" });
    await page.mouse.wheel({ deltaY: 100 });
    await until("the wheel", () => inputEvents().some((e) => e.e === "wheel"));
    const presses = inputEvents().slice(mark).filter((e) => e.e !== "move");
    const summary = presses.map((e) => `${e.e}${e.b ?? ""}${e.m ? `m${e.m}` : ""}`).join(" ");
    check(summary.startsWith("down1m1 up1m1") && summary.includes("down2 up2") && /wheel/.test(summary),
        `buttons and wheel: '${summary}', expected down1m1 up1m1 ... down2 up2 wheel`);
    const wheel = presses.find((e) => e.e === "wheel");
    check(Math.abs(wheel.dy - 1) < 1e-9, `a 100 px wheel is ${wheel.dy} lines, expected 1`);
    const wheelMark = inputEvents().length;
    await page.evaluate((p) => {
        const canvas = document.getElementById("view");
        for (const deltaY of [100, 50, -30]) {
            canvas.dispatchEvent(new WheelEvent("wheel", { clientX: p.x, clientY: p.y, deltaY, deltaMode: 0, bubbles: true, cancelable: true }));
        }
    }, at(800, 450));
    await until("the summed wheel", () => inputEvents().slice(wheelMark).some((e) => e.e === "wheel"));
    const summed = inputEvents().slice(wheelMark).filter((e) => e.e === "wheel");
    check(summed.length === 1 && Math.abs(summed[0].dy - 1.2) < 1e-9 && near(summed[0], 800, 450),
        `three wheel events in one task: ${JSON.stringify(summed)}, expected one of dy 1.2 at (800, 450)`);
    const menuSuppressed = await page.$eval("#view", (canvas) => !canvas.dispatchEvent(new MouseEvent("contextmenu", { cancelable: true })));
    check(menuSuppressed, "the canvas lets the context menu open");

    // Keys while the canvas has focus: the table's index, d down/up, and printable characters.
    const keyMark = inputEvents().length;
    await page.keyboard.press("Tab");
    await page.keyboard.type("a");
    await page.keyboard.press("NumpadEnter");
    await until("NumpadEnter released", () => inputEvents().slice(keyMark).some((e) => e.e === "key" && e.k === 15 && !e.d));
    const keys = inputEvents().slice(keyMark).filter((e) => e.e === "key" || e.e === "char")
        .map((e) => (e.e === "key" ? `k${e.k}${e.d ? "+" : "-"}` : `c${e.c}`)).join(" ");
    check(keys === "k0+ k0- k16+ c97 k16- k15+ k15-", `keys: '${keys}', expected 'k0+ k0- k16+ c97 k16- k15+ k15-' (Tab, a, NumpadEnter)`);
    check(await page.evaluate(() => document.activeElement === document.getElementById("view")),
        "Tab moved the focus off the canvas: it should go to ImGui");

    // Latency: a frame echoing the last batch's seq closes every batch up to it.
    const lastSeq = messagesOf("input").at(-1).seq;
    current().ws.send(frameMessage(8, lastSeq, red));
    await waitFor(page, "latencies of the batches", (seq) => window.hmps.lastHeader && window.hmps.lastHeader.inputSeq === seq, lastSeq);
    const latencies = await page.evaluate(() => window.hmps.latencies);
    check(latencies.length >= 1 && latencies.every((ms) => ms >= 0), `latencies ${latencies}`);

    // The status bar: pause/resume and record/stop send commands; downloads are DOM links.
    current().ws.send(status({ frame: 8, running: true, time: 1.25, step: 125, achieved_speed: 0.9 }));
    await waitFor(page, "the Pause label", () => document.getElementById("pause").textContent === "Pause");
    await page.click("#pause");
    await until("a pause command", () => messagesOf("command").some((m) => m.name === "pause"));
    current().ws.send(status({ frame: 9, recording: { active: true, frames: 45, seconds: 1.5 } }));
    await waitFor(page, "the Stop recording label", () => document.getElementById("record").textContent === "Stop recording");
    await page.click("#record");
    await until("a record_stop command", () => messagesOf("command").some((m) => m.name === "record_stop"));
    current().ws.send(JSON.stringify({ type: "outputs", files: [{ name: "summary.json", bytes: 2048, kind: "summary" },
        { name: "recording-001.mp4", bytes: 3 << 20, kind: "movie" }] }));
    current().ws.send(JSON.stringify({ type: "recorded", name: "recording-001.mp4" }));
    current().ws.send(JSON.stringify({ type: "error", message: "material.poisson: 0.6 is outside -1 < x < 0.5" }));
    await waitFor(page, "the error shown", () => !document.getElementById("error").hidden);
    const bar = await page.evaluate(() => ({
        links: [...document.querySelectorAll("#downloads a")].map((a) => [a.getAttribute("href"), a.download]),
        error: document.getElementById("error").textContent, recorded: window.hmps.recorded,
    }));
    check(JSON.stringify(bar.links) === JSON.stringify([["/download/summary.json", "summary.json"], ["/download/recording-001.mp4", "recording-001.mp4"]]),
        `download links ${JSON.stringify(bar.links)}`);
    check(bar.error.includes("0.6 is outside"), `the error line shows '${bar.error}'`);
    check(bar.recorded.includes("recording-001.mp4"), "the recorded message was not kept");

    // Reconnect: the server closes, the page comes back with a new connection; as a viewer it
    // sends no input and offers "Take control".
    fake.role = "viewer";
    current().ws.close(1001, "server restarting");
    await waitFor(page, "the page connected again", () => window.hmps.connection === "open" && window.hmps.hello.role === "viewer", undefined, 10000);
    check(fake.connections.length === 2, `${fake.connections.length} connections after the reconnect, expected 2`);
    point = at(100, 100);
    await page.mouse.click(point.x, point.y);
    await page.click("#take-control");
    await until("a take_control command", () => messagesOf("command").some((m) => m.name === "take_control"));
    check(messagesOf("input").length === 0, "a viewer sent input");
    check(await page.$eval("#pause", (button) => button.disabled), "a viewer's pause button is enabled");

    check(consoleProblems.length === 0, `CSP problems: ${consoleProblems.join("; ")}`);
    check(pageErrors.length === 0, `errors thrown in the page: ${pageErrors.join("; ")}`);
}

let passed = false;
const browser = await puppeteer.launch({ executablePath: chromiumPath, headless: true, args: chromiumArguments });
try {
    await run(await browser.newPage());
    passed = true;
} catch (error) {
    console.error(`${name}: FAILED: ${error instanceof Failure ? error.message : error.stack}`);
} finally {
    await browser.close().catch(() => {});
    server.close();
    sockets.close();
}
console.log(`${name}: ${passed ? "PASSED" : "FAILED"}`);
process.exit(passed ? 0 : 1);
