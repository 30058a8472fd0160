// The page of `hmps serve` (SERVE.md §4.3, §4.5): shows the frames the server renders, sends
// back the pointer, wheel and keys, and offers an HTML status bar with the few controls that
// must be DOM elements (pause, record, downloads). The ImGui panel inside the frame is the main
// interface. No inline script or style anywhere: the server's CSP forbids them.
"use strict";

(() => {
    const FRAME_MAGIC = 0x46504d48; // "HMPF", little-endian
    const FRAME_HEADER_BYTES = 32;
    const FLAG_STILL = 1, FLAG_RECORDING = 2, FLAG_PAUSED = 4, FLAG_FAILURE = 8;
    const MAX_EVENTS_PER_MESSAGE = 256; // the server's limit per input message
    // KeyboardEvent.code of the keys the server knows, index = the position in
    // render/input_event.hpp's Key list (layout independent: ImGui's navigation and shortcuts).
    const KEY_CODES = ["Tab", "ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "PageUp",
        "PageDown", "Home", "End", "Insert", "Delete", "Backspace", "Space", "Enter", "Escape",
        "NumpadEnter", "KeyA", "KeyC", "KeyV", "KeyX", "KeyY", "KeyZ"];
    const KEY_INDEX = new Map(KEY_CODES.map((code, index) => [code, index]));
    // DOM button numbers (0 left, 1 middle, 2 right) to the protocol's (0 left, 1 right,
    // 2 middle), and the DOM `buttons` bit of each DOM button.
    const PROTOCOL_BUTTON = new Map([[0, 0], [1, 2], [2, 1]]);
    const BUTTONS_BIT = new Map([[0, 1], [1, 4], [2, 2]]);
    const RECONNECT_FIRST_MS = 500, RECONNECT_MAX_MS = 10000;
    const KEEP_LATENCIES = 10000;

    const element = (id) => document.getElementById(id);
    const canvas = element("view");
    const context = canvas.getContext("2d", { alpha: false });
    const ui = {
        connection: element("connection"), role: element("role"), scene: element("scene"),
        time: element("time"), step: element("step"), speed: element("speed"),
        fps: element("fps"), recording: element("recording"), pause: element("pause"),
        record: element("record"), takeControl: element("take-control"),
        error: element("error"), notice: element("notice"), downloads: element("downloads"),
    };

    // What the end-to-end test reads (tests/browser/e2e.mjs); also handy in the console.
    const hmps = {
        connection: "connecting", // connecting, open, closed
        hello: null, status: null, outputs: [], recorded: [], errors: [],
        frames: 0,          // frame messages received
        drawn: 0,           // frames drawn on the canvas (and acknowledged)
        decodeErrors: 0,    // frames whose header or JPEG could not be read
        frameBytes: 0,      // JPEG bytes received
        lastHeader: null,   // {frame, width, height, inputSeq, flags, time} of the last drawn
        inputSeq: 0,        // seq of the last input batch sent
        latencies: [],      // ms from sending batch k to drawing the first frame with input_seq >= k
        command: (name, count) => sendCommand(name, count),
    };
    window.hmps = hmps;

    let socket = null;
    let reconnectDelay = RECONNECT_FIRST_MS;
    let shownFailure = "";

    // --- frames: one decode at a time, a newer frame replaces the one waiting --------------

    let decoding = false;
    let waitingFrame = null;     // {header, jpeg} not yet decoded
    const sentBatches = [];      // {seq, sentAt} waiting for a frame that applied them
    const drawTimes = [];        // performance.now() of recent draws, for the fps figure

    function readHeader(buffer) {
        if (buffer.byteLength < FRAME_HEADER_BYTES) return null;
        const view = new DataView(buffer);
        if (view.getUint32(0, true) !== FRAME_MAGIC || view.getUint16(4, true) !== 1) return null;
        const headerBytes = view.getUint16(6, true);
        if (headerBytes < FRAME_HEADER_BYTES || headerBytes > buffer.byteLength) return null;
        return {
            frame: view.getUint32(8, true), width: view.getUint16(12, true),
            height: view.getUint16(14, true), inputSeq: view.getUint32(16, true),
            flags: view.getUint32(20, true), time: view.getFloat64(24, true), headerBytes,
        };
    }

    function receiveFrame(buffer) {
        hmps.frames += 1;
        const header = readHeader(buffer);
        if (!header) {
            hmps.decodeErrors += 1;
            return;
        }
        hmps.frameBytes += buffer.byteLength - header.headerBytes;
        // A frame that waits is dropped for the newer one; acknowledging the newer one frees
        // both at the server (an ack frees that frame and every older one).
        waitingFrame = {
            header, connection: socket,
            jpeg: new Blob([buffer.slice(header.headerBytes)], { type: "image/jpeg" }),
        };
        if (!decoding) decodeNext();
    }

    async function decodeNext() {
        const next = waitingFrame;
        waitingFrame = null;
        if (!next) return;
        decoding = true;
        const { header } = next;
        try {
            const bitmap = await createImageBitmap(next.jpeg);
            if (canvas.width !== header.width || canvas.height !== header.height) {
                canvas.width = header.width;
                canvas.height = header.height;
            }
            context.drawImage(bitmap, 0, 0, canvas.width, canvas.height);
            bitmap.close();
            frameDrawn(header);
        } catch (error) {
            hmps.decodeErrors += 1;
        }
        // Acknowledged even when the JPEG was bad: the server's window must not stay full. Only
        // on the connection that sent it (frame numbers mean nothing to a new one).
        if (next.connection === socket) send({ type: "ack", frame: header.frame });
        decoding = false;
        if (waitingFrame) decodeNext();
    }

    // Frames drawn in the last second; also refreshed once a second, so an idle server
    // (nothing changes, nothing is sent) shows 0.
    function showFps(now) {
        while (drawTimes.length > 0 && drawTimes[0] < now - 1000) drawTimes.shift();
        ui.fps.textContent = String(drawTimes.length);
    }
    setInterval(() => showFps(performance.now()), 1000);

    function frameDrawn(header) {
        const now = performance.now();
        hmps.drawn += 1;
        hmps.lastHeader = header;
        while (sentBatches.length > 0 && sentBatches[0].seq <= header.inputSeq) {
            hmps.latencies.push(now - sentBatches.shift().sentAt);
        }
        if (hmps.latencies.length > KEEP_LATENCIES) hmps.latencies.splice(0, hmps.latencies.length - KEEP_LATENCIES);
        drawTimes.push(now);
        showFps(now);
        canvas.classList.toggle("failure", (header.flags & FLAG_FAILURE) !== 0);
        canvas.classList.toggle("recording", (header.flags & FLAG_RECORDING) !== 0);
        canvas.dataset.still = String((header.flags & FLAG_STILL) !== 0);
        canvas.dataset.paused = String((header.flags & FLAG_PAUSED) !== 0);
    }

    // --- input: coalesced moves, presses and keys in order -----------------------------------

    let pending = [];            // events of the next batch
    let flushScheduled = false;
    const keysDown = new Set();  // Key indices held, released when the canvas loses focus

    function controlling() {
        return socket !== null && socket.readyState === WebSocket.OPEN &&
            hmps.hello !== null && hmps.hello.role === "controller";
    }

    function modifiers(event) {
        return (event.shiftKey ? 1 : 0) | (event.ctrlKey ? 2 : 0) | (event.altKey ? 4 : 0) |
            (event.metaKey ? 8 : 0);
    }

    // CSS pixels of the canvas to frame pixels, inside the frame (the server rejects
    // coordinates outside it; a captured pointer can leave the canvas).
    function framePoint(event) {
        const rect = canvas.getBoundingClientRect();
        const clamp = (value, size) => Math.min(Math.max(value, 0), size - 1);
        const x = (event.clientX - rect.left) * canvas.width / Math.max(rect.width, 1);
        const y = (event.clientY - rect.top) * canvas.height / Math.max(rect.height, 1);
        return { x: clamp(x, canvas.width), y: clamp(y, canvas.height) };
    }

    // Sends the events gathered so far as one batch.
    function flush() {
        if (pending.length === 0) return;
        const events = pending;
        pending = [];
        if (!controlling()) return;
        hmps.inputSeq += 1;
        sentBatches.push({ seq: hmps.inputSeq, sentAt: performance.now() });
        if (sentBatches.length > 1000) sentBatches.shift();
        send({ type: "input", seq: hmps.inputSeq, events });
    }

    function scheduleFlush() {
        if (flushScheduled) return;
        flushScheduled = true;
        requestAnimationFrame(() => {
            flushScheduled = false;
            flush();
        });
    }

    // A move replaces a move that is the last event waiting: at most one move per animation
    // frame between the other events, whose order is kept.
    function queueMove(event) {
        const { x, y } = framePoint(event);
        const move = { e: "move", x, y, m: modifiers(event) };
        if (pending.length > 0 && pending[pending.length - 1].e === "move") pending[pending.length - 1] = move;
        else pending.push(move);
        if (pending.length >= MAX_EVENTS_PER_MESSAGE) flush();
        else scheduleFlush();
    }

    // Presses, releases and keys go at once, after the moves and wheel turns waiting before
    // them (so the server sees the pointer where the press happened).
    function sendNow(event) {
        pending.push(event);
        flush();
    }

    function pointerButton(event, down) {
        const button = PROTOCOL_BUTTON.get(event.button);
        if (button === undefined) return;
        const { x, y } = framePoint(event);
        sendNow({ e: down ? "down" : "up", x, y, b: button, m: modifiers(event) });
    }

    canvas.addEventListener("pointerdown", (event) => {
        canvas.focus();
        try {
            canvas.setPointerCapture(event.pointerId);
        } catch (error) {
            // The pointer is already gone (released before this handler ran): nothing to capture.
        }
        event.preventDefault();
        queueMove(event);
        pointerButton(event, true);
    });
    canvas.addEventListener("pointermove", (event) => {
        queueMove(event);
        // A second button pressed or released while another is held comes as a move with
        // `button` set (chorded buttons).
        if (event.button >= 0 && BUTTONS_BIT.has(event.button)) {
            pointerButton(event, (event.buttons & BUTTONS_BIT.get(event.button)) !== 0);
        }
    });
    canvas.addEventListener("pointerup", (event) => {
        queueMove(event);
        pointerButton(event, false);
    });
    canvas.addEventListener("pointercancel", (event) => pointerButton(event, false));
    canvas.addEventListener("contextmenu", (event) => event.preventDefault());
    canvas.addEventListener("wheel", (event) => {
        event.preventDefault();
        // Lines, + towards the user as in the DOM; a pixel delta of 100 is one notch in
        // Chromium and Firefox.
        const scale = event.deltaMode === 0 ? 1 / 100 : event.deltaMode === 1 ? 1 : 3;
        const { x, y } = framePoint(event);
        const wheel = { e: "wheel", x, y, dy: event.deltaY * scale, m: modifiers(event) };
        // Wheel events come as fast as moves (a touchpad: one per animation frame or more);
        // summed into the last waiting wheel they go with the next animation frame, so the
        // messages stay well under the server's rate limit and no turn is lost.
        const last = pending[pending.length - 1];
        if (last && last.e === "wheel" && last.m === wheel.m) {
            wheel.dy += last.dy;
            pending[pending.length - 1] = wheel;
        } else {
            pending.push(wheel);
        }
        scheduleFlush();
    }, { passive: false });

    function sendKey(index, down, event) {
        if (down) keysDown.add(index);
        else keysDown.delete(index);
        sendNow({ e: "key", k: index, d: down, m: modifiers(event) });
    }

    canvas.addEventListener("keydown", (event) => {
        const index = KEY_INDEX.get(event.code);
        // Printable: one code point, and no Ctrl/Meta (those are shortcuts, not text).
        const printable = [...event.key].length === 1 && !event.ctrlKey && !event.metaKey;
        if (index === undefined && !printable) return;
        event.preventDefault();
        // Held keys repeat in ImGui from the held state; repeated characters are text.
        if (index !== undefined && !event.repeat) sendKey(index, true, event);
        if (printable) sendNow({ e: "char", c: event.key.codePointAt(0) });
    });
    canvas.addEventListener("keyup", (event) => {
        const index = KEY_INDEX.get(event.code);
        if (index === undefined) return;
        event.preventDefault();
        sendKey(index, false, event);
    });
    canvas.addEventListener("blur", () => {
        for (const index of [...keysDown]) sendKey(index, false, { shiftKey: false, ctrlKey: false, altKey: false, metaKey: false });
    });

    // --- the status bar ----------------------------------------------------------------------

    function sendCommand(name, count) {
        const message = { type: "command", name };
        if (count !== undefined) message.count = count;
        send(message);
    }

    ui.pause.addEventListener("click", () => {
        sendCommand(hmps.status && hmps.status.running ? "pause" : "resume");
    });
    ui.record.addEventListener("click", () => {
        const active = hmps.status && hmps.status.recording && hmps.status.recording.active;
        sendCommand(active ? "record_stop" : "record_start");
    });
    ui.takeControl.addEventListener("click", () => sendCommand("take_control"));

    function showError(message) {
        hmps.errors.push(message);
        ui.error.textContent = message;
        ui.error.hidden = false;
    }

    function formatNumber(value, digits) {
        return typeof value === "number" && Number.isFinite(value) ? value.toFixed(digits) : "-";
    }

    function formatBytes(bytes) {
        if (!(bytes >= 0)) return "";
        if (bytes < 1024) return `${bytes} B`;
        if (bytes < 1024 * 1024) return `${(bytes / 1024).toFixed(1)} KiB`;
        return `${(bytes / 1024 / 1024).toFixed(1)} MiB`;
    }

    function updateControls() {
        const controller = controlling();
        const status = hmps.status;
        ui.pause.disabled = !controller || !status;
        ui.record.disabled = !controller || !status;
        ui.takeControl.hidden = !(hmps.hello && hmps.hello.role === "viewer") || !socket ||
            socket.readyState !== WebSocket.OPEN;
        ui.pause.textContent = status && status.running ? "Pause" : "Resume";
        const recording = status && status.recording && status.recording.active;
        ui.record.textContent = recording ? "Stop recording" : "Record";
        ui.record.classList.toggle("active", Boolean(recording));
    }

    function showStatus(status) {
        hmps.status = status;
        if (typeof status.role === "string" && hmps.hello) hmps.hello.role = status.role;
        ui.time.textContent = formatNumber(status.time, 3);
        ui.step.textContent = typeof status.step === "number" ? String(status.step) : "-";
        const speed = formatNumber(status.speed, 2);
        const achieved = formatNumber(status.achieved_speed, 2);
        ui.speed.textContent = status.running ? `${achieved}x of ${speed}x` : `${speed}x (paused)`;
        const recording = status.recording || {};
        ui.recording.textContent = recording.active
            ? `REC ${formatNumber(recording.seconds, 1)} s, ${recording.frames} frames` : "";
        ui.recording.classList.toggle("active", Boolean(recording.active));
        if (status.failure && status.failure !== shownFailure) showError(status.failure);
        shownFailure = status.failure || "";
        ui.role.textContent = hmps.hello ? hmps.hello.role : "";
        updateControls();
    }

    function showOutputs(files) {
        hmps.outputs = files;
        ui.downloads.replaceChildren(...files.map((file) => {
            const item = document.createElement("li");
            const link = document.createElement("a");
            link.href = `/download/${encodeURIComponent(file.name)}`;
            link.download = file.name;
            link.textContent = file.name;
            item.append(link);
            const size = formatBytes(file.bytes);
            if (size) item.append(` ${size}`);
            return item;
        }));
    }

    function receiveText(text) {
        let message;
        try {
            message = JSON.parse(text);
        } catch (error) {
            showError(`unreadable message from the server: ${text.slice(0, 80)}`);
            return;
        }
        switch (message.type) {
        case "hello":
            hmps.hello = message;
            ui.scene.textContent = message.scene || "";
            ui.role.textContent = message.role || "";
            if (message.width > 0 && message.height > 0 &&
                (canvas.width !== message.width || canvas.height !== message.height)) {
                canvas.width = message.width;
                canvas.height = message.height;
            }
            reconnectDelay = RECONNECT_FIRST_MS;
            updateControls();
            break;
        case "status":
            showStatus(message);
            break;
        case "outputs":
            showOutputs(Array.isArray(message.files) ? message.files : []);
            break;
        case "recorded":
            hmps.recorded.push(message.name);
            ui.notice.textContent = `recorded ${message.name}`;
            ui.notice.hidden = false;
            break;
        case "error":
            showError(message.message);
            break;
        default:
            break; // a newer server's message this page does not know
        }
    }

    // --- the connection ----------------------------------------------------------------------

    function send(message) {
        if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
    }

    function setConnection(state, text) {
        hmps.connection = state;
        ui.connection.textContent = text;
        ui.connection.className = `connection ${state}`;
        updateControls();
    }

    function connect() {
        setConnection("connecting", "connecting");
        const scheme = location.protocol === "https:" ? "wss" : "ws";
        // The cookie the first GET /?token= set authenticates this request.
        socket = new WebSocket(`${scheme}://${location.host}/ws`, "hmps.v1");
        socket.binaryType = "arraybuffer";
        socket.addEventListener("open", () => {
            setConnection("open", "connected");
            ui.error.hidden = true;
        });
        socket.addEventListener("message", (event) => {
            if (typeof event.data === "string") receiveText(event.data);
            else receiveFrame(event.data);
        });
        socket.addEventListener("close", (event) => {
            socket = null;
            waitingFrame = null;
            sentBatches.length = 0;
            pending = [];
            const seconds = (reconnectDelay / 1000).toFixed(1);
            const reason = event.reason ? ` (${event.reason})` : "";
            setConnection("closed", `disconnected${reason}, retrying in ${seconds} s`);
            setTimeout(connect, reconnectDelay);
            reconnectDelay = Math.min(reconnectDelay * 2, RECONNECT_MAX_MS);
        });
    }

    connect();
})();
