// What the two browser tests share: the skip rule (exit 77, which ctest reports as skipped,
// with the reason printed) when Chromium or the npm packages are missing, the assertion
// helper, and waiting for a condition in the page with a message that says what was awaited.
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

export const SKIP = 77;
export const here = path.dirname(fileURLToPath(import.meta.url));
export const repository = path.resolve(here, "..", "..");
export const chromiumPath = process.env.HMPS_CHROMIUM || "/usr/lib/chromium/chromium";
// Debian's Chromium in a container: no sandbox (no user namespaces), no GPU, /dev/shm small.
export const chromiumArguments = ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"];

export class Failure extends Error {}

export function check(condition, message) {
    if (!condition) throw new Failure(message);
}

export const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// Exits with SKIP and the reason when Chromium or puppeteer-core is missing; else returns
// puppeteer-core's default export.
export async function puppeteerOrSkip(name, modules = ["puppeteer-core"]) {
    const skip = (reason) => {
        console.log(`${name}: SKIPPED: ${reason}`);
        process.exit(SKIP);
    };
    try {
        fs.accessSync(chromiumPath, fs.constants.X_OK);
    } catch (error) {
        skip(`no Chromium at ${chromiumPath} (scripts/setup --browser installs Debian's chromium)`);
    }
    for (const module of modules) {
        if (!fs.existsSync(path.join(here, "node_modules", module, "package.json"))) {
            skip(`no ${path.join(here, "node_modules", module)} (scripts/setup --browser runs npm ci in tests/browser)`);
        }
    }
    return (await import("puppeteer-core")).default;
}

// Waits until predicate(arg) is truthy in the page and returns its value; a timeout names what
// was awaited and shows window.hmps.
export async function waitFor(page, what, predicate, arg, timeout = 15000) {
    try {
        const handle = await page.waitForFunction(predicate, { timeout, polling: 50 }, arg);
        return await handle.jsonValue();
    } catch (error) {
        let state = "(page unreadable)";
        try {
            state = await page.evaluate(() => JSON.stringify({
                connection: window.hmps.connection, drawn: window.hmps.drawn,
                lastHeader: window.hmps.lastHeader, errors: window.hmps.errors, status: window.hmps.status,
            }));
        } catch (ignored) { /* the page itself is gone: the message says so */ }
        throw new Failure(`timed out after ${timeout / 1000} s waiting for ${what}: ${error.message.split("\n")[0]}; page: ${state.slice(0, 2000)}`);
    }
}
