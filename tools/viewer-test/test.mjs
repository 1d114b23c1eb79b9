// The viewer in a real browser: Debian's headless chromium loads <folder>/viewer.html from the
// file system and the test checks that
// - the page and its files fit the size bound, and the first frame is drawn within the time bound
//   (the fastest of three loads);
// - no console error, no failed load, no request other than file:// (every request is routed);
// - the canvas is not blank;
// - at two times set with the timeline's slider, the followed robot's base is where the data put
//   it (the page's state against this script's own decoding of data.js), its links are where
//   the model's kinematics put them (reference positions in data.js), and the robot is drawn
//   there on screen (the pixels at the projected base change when that robot is hidden);
// - the motion menu switches motions, and play advances the time;
// and saves a screenshot.
//
//   node test.mjs <folder> [--screenshot file.png] [--max-first-frame-ms 2000] [--max-mb 15]

import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';

// No background networking, updates or sync (the closed network refuses them); WebGL on
// SwiftShader, the software renderer, as on a machine without a GPU.
const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
];

function parseArgs(argv) {
  const options = { folder: null, screenshot: null, maxFirstFrameMs: 2000, maxMb: 15 };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--screenshot') options.screenshot = argv[++i];
    else if (a === '--max-first-frame-ms') options.maxFirstFrameMs = Number(argv[++i]);
    else if (a === '--max-mb') options.maxMb = Number(argv[++i]);
    else options.folder = a;
  }
  if (!options.folder) throw new Error('usage: node test.mjs <folder> [--screenshot file.png]');
  // The screenshot is always saved: beside the page unless a path is given.
  options.screenshot ??= path.join(options.folder, 'viewer-screenshot.png');
  return options;
}

/** Loads of the page whose fastest first frame is held to the bound. */
const LOADS = 3;

const failures = [];
function check(ok, what) {
  console.log((ok ? 'ok   ' : 'FAIL ') + what);
  if (!ok) failures.push(what);
}

function folderBytes(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).reduce((sum, e) => {
    const p = path.join(dir, e.name);
    return sum + (e.isDirectory() ? folderBytes(p) : fs.statSync(p).size);
  }, 0);
}

/** window.VIEWER_DATA of data.js, and an independent decoder of its packed channels. */
function readData(folder) {
  const script = fs.readFileSync(path.join(folder, 'viewer', 'data.js'), 'utf8');
  const prefix = 'window.VIEWER_DATA = ';
  if (!script.startsWith(prefix)) throw new Error('data.js does not set window.VIEWER_DATA');
  return JSON.parse(script.slice(prefix.length).trim().replace(/;$/, ''));
}

function unpack(packed) {
  const bytes = zlib.inflateRawSync(Buffer.from(packed.data, 'base64'));
  const n = packed.frames;
  return (channel, frame) => {
    let level = 0;
    for (let i = 0; i <= frame; i++) level = (level + bytes.readUInt16LE(2 * (channel * n + i))) & 0xffff;
    return packed.lo[channel] + packed.step[channel] * level;
  };
}

function distance(a, b) {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** Statistics of the canvas, or of a square patch of it (page coordinates), read in the page. */
async function pixels(page, patch) {
  return page.evaluate((patch) => {
    const source = window.viewerState.canvas();
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const g = copy.getContext('2d');
    g.drawImage(source, 0, 0);
    const scale = source.width / source.clientWidth;
    const [x, y, w, h] = patch
      ? [Math.round(patch.x * scale) - patch.r, Math.round(patch.y * scale) - patch.r, 2 * patch.r + 1, 2 * patch.r + 1]
      : [0, 0, source.width, source.height];
    const data = g.getImageData(x, y, w, h).data;
    let sum = 0;
    let sum2 = 0;
    const colors = new Set();
    for (let i = 0; i < data.length; i += 4) {
      const l = 0.299 * data[i] + 0.587 * data[i + 1] + 0.114 * data[i + 2];
      sum += l;
      sum2 += l * l;
      colors.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    }
    const n = data.length / 4;
    return { values: patch ? Array.from(data) : null, std: Math.sqrt(Math.max(sum2 / n - (sum / n) ** 2, 0)), colors: colors.size };
  }, patch);
}

function meanAbsDiff(a, b) {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += Math.abs(a[i] - b[i]);
  return s / a.length;
}

async function scrubTo(page, t) {
  await page.$eval('#scrub', (el, t) => {
    el.value = String(t);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, t);
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => resolve())));
}

async function waitForMotion(page, name) {
  await page.waitForFunction((name) => window.viewerState.motion === name && window.viewerState.ready, name, { timeout: 20000 });
}

/** The followed robot's base at two times: state against data, links against the model, pixels. */
async function checkBase(page, motion, decode) {
  const state = await page.evaluate(() => ({ followed: window.viewerState.followed, tracks: window.viewerState.tracks() }));
  const track = motion.tracks.find((t) => t.label === state.followed);
  const frames = [...new Set(motion.checks.map((c) => c.frame))];
  if (frames.length === 0) frames.push(Math.floor(0.3 * (track.frames - 1)), Math.floor(0.7 * (track.frames - 1)));
  for (const frame of frames) {
    const t = frame * motion.dt;
    await scrubTo(page, t);
    const s = await page.evaluate(() => ({ time: window.viewerState.time, base: window.viewerState.basePosition }));
    const expected = [0, 1, 2].map((c) => decode(track.q + c, frame));
    check(Math.abs(s.time - t) < 1e-9, `${motion.name}: the slider set the time to ${t.toFixed(2)} s (page: ${s.time.toFixed(4)})`);
    const error = distance(s.base, expected);
    check(error < 1e-6, `${motion.name} at ${t.toFixed(2)} s: base of "${track.label}" at the data's [${expected.map((x) => x.toFixed(4))}] (page off by ${error.toExponential(2)} m)`);
    for (const c of motion.checks.filter((c) => c.frame === frame)) {
      const p = await page.evaluate(([l, k]) => window.viewerState.linkPosition(l, k), [c.track, c.link]);
      const e = distance(p, c.position);
      check(e < 2e-3, `${motion.name} at ${t.toFixed(2)} s: link ${c.link} of "${c.track}" where the model's kinematics put it (off by ${(e * 1e3).toFixed(3)} mm)`);
    }
    await checkDrawnAt(page, track.label, state.tracks, s.base, `${motion.name} at ${t.toFixed(2)} s`);
  }
}

/** The pixels around the projected base change when the followed robot alone is hidden. */
async function checkDrawnAt(page, label, tracks, base, what) {
  const others = tracks.filter((t) => t.label !== label && t.visible).map((t) => t.label);
  await page.evaluate(([others]) => {
    window.viewerState.setFollow(false);
    others.forEach((l) => window.viewerState.setTrackVisible(l, false));
    window.viewerState.render();
  }, [others]);
  const at = await page.evaluate((b) => window.viewerState.project(b), base);
  const size = page.viewportSize();
  check(at.x > 0 && at.y > 0 && at.x < size.width && at.y < size.height, `${what}: the base projects into the view at (${at.x.toFixed(0)}, ${at.y.toFixed(0)}) px`);
  const corner = { x: 0.97 * size.width, y: 0.97 * size.height, r: 6 };
  const shown = await pixels(page, { ...at, r: 6 });
  const shownCorner = await pixels(page, corner);
  await page.evaluate((l) => { window.viewerState.setTrackVisible(l, false); window.viewerState.render(); }, label);
  const hidden = await pixels(page, { ...at, r: 6 });
  const hiddenCorner = await pixels(page, corner);
  const d = meanAbsDiff(shown.values, hidden.values);
  const control = meanAbsDiff(shownCorner.values, hiddenCorner.values);
  check(d > 8 && control < 1, `${what}: "${label}" drawn at its base (pixels there change by ${d.toFixed(1)} when it is hidden, far away by ${control.toFixed(1)})`);
  await page.evaluate(([label, others]) => {
    [label].concat(others).forEach((l) => window.viewerState.setTrackVisible(l, true));
    window.viewerState.setFollow(true);
    window.viewerState.render();
  }, [label, others]);
}

/** Force arrows where the data have forces, and a push arrow during a push. */
async function checkArrows(page, motion) {
  const t = 0.5 * (motion.frames - 1) * motion.dt;
  await scrubTo(page, t);
  const arrows = await page.evaluate(() => window.viewerState.arrows());
  const withFeet = motion.tracks.some((tr) => tr.visible && tr.foot_forces !== null);
  check(!withFeet || arrows.feet > 0, `${motion.name} at ${t.toFixed(2)} s: ${arrows.feet} foot force arrows, ${arrows.net} at the CoM`);
  for (const track of motion.tracks.filter((tr) => tr.visible)) {
    for (const push of track.pushes) {
      await scrubTo(page, push.start - motion.t0 + 0.5 * push.duration);
      const during = await page.evaluate(() => window.viewerState.arrows().pushes);
      await scrubTo(page, push.start - motion.t0 + push.duration + 0.1);
      const after = await page.evaluate(() => window.viewerState.arrows().pushes);
      check(during > 0 && after === 0, `${motion.name}: the push on "${track.label}" at ${push.start.toFixed(2)} s drawn during it (${during} arrow), not after (${after})`);
    }
  }
}

async function main() {
  const options = parseArgs(process.argv.slice(2));
  const folder = path.resolve(options.folder);
  const html = path.join(folder, 'viewer.html');
  const bytes = fs.statSync(html).size + folderBytes(path.join(folder, 'viewer'));
  check(bytes <= options.maxMb * 1e6, `page and its files: ${(bytes / 1e6).toFixed(2)} MB (bound ${options.maxMb} MB)`);
  const data = readData(folder);

  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'viewer-test-profile-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1280, height: 800 },
  });
  const requests = [];
  const refused = [];
  const failed = [];
  const errors = [];
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file://')) return route.continue();
    refused.push(url);
    return route.abort();
  });
  const watch = (tab) => {
    tab.on('request', (r) => requests.push(r.url()));
    tab.on('requestfailed', (r) => failed.push(`${r.url()}: ${r.failure() && r.failure().errorText}`));
    tab.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    tab.on('pageerror', (e) => errors.push(String(e)));
  };
  const page = context.pages()[0] || (await context.newPage());
  watch(page);

  try {
    // The first frame, from navigation start: the fastest of LOADS loads of the page, each in a
    // new tab (on a shared machine a single load can be slowed by other processes).
    const loads = [];
    for (let k = 0; k < LOADS; k++) {
      const tab = await context.newPage();
      watch(tab);
      await tab.goto(pathToFileURL(html).href);
      await tab.waitForFunction(() => window.viewerState && window.viewerState.ready, null, { timeout: 30000 });
      loads.push(await tab.evaluate(() => window.viewerState.timings));
      await tab.close();
    }
    const fastest = loads.reduce((a, b) => (b.firstFrame < a.firstFrame ? b : a));
    const steps = Object.entries(fastest).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(', ');
    check(fastest.firstFrame <= options.maxFirstFrameMs,
      `first frame drawn ${fastest.firstFrame.toFixed(0)} ms after navigation, the fastest of ${LOADS} loads (${loads.map((l) => l.firstFrame.toFixed(0)).join(', ')} ms; bound ${options.maxFirstFrameMs} ms; ms after navigation: ${steps})`);

    await page.goto(pathToFileURL(html).href);
    await page.waitForFunction(() => window.viewerState && window.viewerState.ready, null, { timeout: 30000 });
    const canvas = await pixels(page, null);
    check(canvas.std > 5 && canvas.colors > 200, `canvas not blank (luminance std ${canvas.std.toFixed(1)}, ${canvas.colors} colours)`);

    const first = data.motions[0];
    check((await page.evaluate(() => window.viewerState.motion)) === first.name, `opens on motion ${first.name}`);
    await checkBase(page, first, unpack(first.packed));

    await checkArrows(page, first);

    await page.click('#play');
    const before = await page.evaluate(() => window.viewerState.time);
    await page.waitForTimeout(600);
    const after = await page.evaluate(() => window.viewerState.time);
    check(after !== before && (await page.evaluate(() => window.viewerState.playing)), `play advances the time (${before.toFixed(2)} → ${after.toFixed(2)} s)`);
    await page.selectOption('#speed', '0.1');
    check((await page.evaluate(() => window.viewerState.speed)) === 0.1, 'speed menu sets 0.1×');
    await page.selectOption('#speed', '2');
    check((await page.evaluate(() => window.viewerState.speed)) === 2, 'speed menu sets 2×');
    await page.click('#play');
    check(!(await page.evaluate(() => window.viewerState.playing)), 'pause stops the time');

    if (data.motions.length > 1) {
      const other = data.motions[data.motions.length - 1];
      await page.selectOption('#motion', other.name);
      await waitForMotion(page, other.name);
      check(true, `the menu switches to ${other.name}`);
      await checkBase(page, other, unpack(other.packed));
      await page.selectOption('#motion', first.name);
      await waitForMotion(page, first.name);
    } else {
      console.log(`skip the menu switch: one motion (${first.name})`);
    }

    if (options.screenshot) {
      await scrubTo(page, 0.42 * (first.frames - 1) * first.dt);
      await page.evaluate(() => window.viewerState.render());
      await page.screenshot({ path: options.screenshot });
      console.log(`screenshot: ${options.screenshot}`);
    }
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  check(errors.length === 0, `no console error${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(failed.length === 0, `no failed load${failed.length ? ': ' + failed.join(' | ') : ''}`);
  const network = requests.filter((u) => !u.startsWith('file://'));
  check(network.length === 0 && refused.length === 0, `no request other than file:// (${requests.length} file requests${network.length ? '; others: ' + network.join(' ') : ''})`);
  if (failures.length > 0) {
    console.log(`${failures.length} check(s) failed`);
    process.exit(1);
  }
  console.log('viewer test passed');
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
