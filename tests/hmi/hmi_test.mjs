// The operator screen's tests in headless Chromium, against `mla hmi replay` and against the
// plant and the controller on loopback (`mla plant serve --no-operator`, `mla control --hmi`).
//
// usage: node tests/hmi/hmi_test.mjs --mla MLA --out DIR --case replay|auth|connection|estop|dropout
//                                    [--hmi-assets DIR]
// Time scale from MLA_HIL_TIME_SCALE (default 5). Exit 0: pass; 1: fail (the reason printed).
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import {
  K, Proc, killAll, hmiUrl, startPlant, startController, startProxy, request, postJson,
  EventStream, openBrowser, badMessages, waitReady, sleep,
} from './lib.mjs';

// dcma-sine-predicted, the clearance monitor warning only (the file says why).
const SCENARIO = new URL('./dcma-sine-predicted-warned.yaml', import.meta.url).pathname;
const TOKEN = 'openmla-hmi-test';

function parseArgs(argv) {
  const o = {};
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (!a.startsWith('--')) throw new Error(`unexpected argument ${a}`);
    o[a.slice(2)] = argv[++i];
  }
  for (const k of ['mla', 'out', 'case']) if (!o[k]) throw new Error(`missing --${k}`);
  o.mla = resolve(o.mla);
  o.out = resolve(o.out);
  if (o['hmi-assets']) o['hmi-assets'] = resolve(o['hmi-assets']);
  return o;
}

function check(cond, message) {
  if (!cond) throw new Error(message);
}

function figure(name, value, unit = '') {
  console.log(`figure ${name} = ${typeof value === 'number' ? +value.toFixed(4) : value}${unit ? ` ${unit}` : ''}`);
}

async function bodyData(page, key) {
  return page.evaluate((k) => document.body.dataset[k], key);
}

async function waitPhase(page, phases, timeoutS) {
  const list = [].concat(phases);
  // A stop that was not asked for ends the wait at once.
  const stops = ['stopping', 'stopped'].filter((p) => !list.includes(p));
  await page.waitForFunction(([l, st]) => l.includes(document.body.dataset.phase) || st.includes(document.body.dataset.phase),
    [list, stops], { timeout: timeoutS * 1000 })
    .catch(async () => {
      throw new Error(`the page did not show ${list.join('/')} within ${timeoutS} s (shows ${await bodyData(page, 'phase')})`);
    });
  const shown = await bodyData(page, 'phase');
  check(list.includes(shown), `waiting for ${list.join('/')}, the arm stopped (the page shows ${shown})`);
}

async function commandResult(page, command, timeoutS = 10) {
  await page.waitForFunction((c) => {
    const s = document.getElementById('command-status');
    return s.dataset.command === c && s.dataset.result && s.dataset.result !== 'pending';
  }, command, { timeout: timeoutS * 1000 });
  return page.evaluate(() => ({ ...document.getElementById('command-status').dataset,
    text: document.getElementById('command-status').textContent }));
}

// Clicks a command button (it must be enabled), confirms when the page asks, returns the reply.
async function command(page, name, { confirm = true } = {}) {
  const button = page.locator(`#commands [data-command="${name}"]`);
  await button.waitFor({ state: 'visible', timeout: 5000 });
  await page.waitForFunction((n) => !document.querySelector(`#commands [data-command="${n}"]`).disabled, name,
    { timeout: 20000 }).catch(() => { throw new Error(`the ${name} button stayed disabled`); });
  await page.evaluate(() => { delete document.getElementById('command-status').dataset.command; });
  await button.click();
  if (confirm) {
    await page.locator('#confirm').waitFor({ state: 'visible', timeout: 5000 })
      .catch(() => { throw new Error(`${name}: no confirmation dialog`); });
    await page.click('#confirm-yes');
  }
  const r = await commandResult(page, name);
  console.log(`${name}: ${r.text}`);
  check(r.result === 'accepted', `${name} was not accepted: ${r.text}`);
  return r;
}

// Pixels of the 3D view, read back through a 2D canvas (the WebGL buffer is preserved).
async function canvasPixels(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view3d');
    const tmp = document.createElement('canvas');
    tmp.width = c.width;
    tmp.height = c.height;
    const ctx = tmp.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const box = (c.dataset.armBox || '').split(',').map(Number);
    return { width: c.width, height: c.height, data: Array.from(d), box };
  });
}

function colourStats(px) {
  const counts = new Map();
  for (let i = 0; i < px.data.length; i += 4) {
    const key = ((px.data[i] >> 3) << 10) | ((px.data[i + 1] >> 3) << 5) | (px.data[i + 2] >> 3);
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  const n = px.data.length / 4;
  const background = Math.max(...counts.values());
  return { distinct: [...counts.values()].filter((c) => c >= 20).length, notBackground: 1 - background / n };
}

// The share of pixels of the box [x0,y0,x1,y1] whose colour changed by more than 32 levels.
function changedShare(a, b, box) {
  const [x0, y0, x1, y1] = box;
  let changed = 0;
  let total = 0;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const i = 4 * (y * a.width + x);
      const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
      total += 1;
      if (d > 32) changed += 1;
    }
  }
  return total ? changed / total : 0;
}

function unionBox(a, b, w, h) {
  const pad = 20;
  return [Math.max(0, Math.min(a[0], b[0]) - pad), Math.max(0, Math.min(a[1], b[1]) - pad),
    Math.min(w, Math.max(a[2], b[2]) + pad), Math.min(h, Math.max(a[3], b[3]) + pad)];
}

async function seek(page, t) {
  await page.evaluate((v) => {
    const s = document.getElementById('replay-slider');
    s.value = String(v);
    s.dispatchEvent(new Event('input'));
    s.dispatchEvent(new Event('change'));
  }, t);
  await page.waitForFunction((v) => Math.abs(Number(document.body.dataset.t) - v) < 0.5, t, { timeout: 15000 })
    .catch(async () => { throw new Error(`seek to ${t} s: the page shows t = ${await bodyData(page, 't')}`); });
  // Two renders after the frame: the canvas shows it.
  const r0 = await page.evaluate(() => Number(document.getElementById('view3d').dataset.renders || 0));
  await page.waitForFunction((r) => Number(document.getElementById('view3d').dataset.renders || 0) >= r + 1, r0, { timeout: 5000 })
    .catch(() => {});
}

async function caseReplay(o) {
  const run = join(o.out, 'run');
  const mk = new Proc(o.mla, ['run', '--out', run], 'mla run');
  check(await mk.wait(600) === 0, `mla run failed:\n${mk.output()}`);
  const args = ['hmi', 'replay', '--run', run, '--listen', '127.0.0.1:0'];
  if (o['hmi-assets']) args.push('--hmi-assets', o['hmi-assets']);
  const server = new Proc(o.mla, args, 'hmi replay');
  const url = hmiUrl(await server.waitFor(/hmi: http:\/\//, 60));
  const scene = (await request(new URL('api/scene', url))).json;
  check(scene && scene.mode === 'replay' && scene.duration_s > 60, `scene: ${JSON.stringify(scene).slice(0, 300)}`);
  figure('duration_s', scene.duration_s, 's');
  const b = await openBrowser();
  try {
    const { page, messages } = b;
    const t0 = Date.now();
    await page.goto(url);
    await waitReady(page);
    figure('ready_after', (Date.now() - t0) / 1000, 's');
    check(await page.locator('#estop').isVisible(), 'the e-stop is not visible in replay');
    check(await page.locator('#estop').isDisabled(), 'the e-stop is enabled in replay');
    check(await page.locator('#replay-bar').isVisible(), 'no replay bar');
    const enabled = await page.locator('#commands [data-command]:enabled').count();
    check(enabled === 0, `${enabled} command buttons enabled in replay`);
    // Pause, then the two instants.
    if ((await page.getAttribute('#replay-play', 'data-playing')) === '1') {
      await page.click('#replay-play');
      await page.waitForFunction(() => document.getElementById('replay-play').dataset.playing === '0', null, { timeout: 5000 });
    }
    await seek(page, 10);
    const a = await canvasPixels(page);
    const stats = colourStats(a);
    figure('canvas_distinct_colours', stats.distinct);
    figure('canvas_not_background', stats.notBackground);
    check(stats.distinct >= 8, `the 3D view shows only ${stats.distinct} colours`);
    check(stats.notBackground >= 0.05, `the 3D view is ${((1 - stats.notBackground) * 100).toFixed(1)} % background`);
    await page.locator('#view3d').screenshot({ path: join(o.out, 'replay-t10.png') });
    const seekT = Math.min(60, scene.duration_s - 1);
    await seek(page, seekT);
    const bpx = await canvasPixels(page);
    await page.locator('#view3d').screenshot({ path: join(o.out, `replay-t${Math.round(seekT)}.png`) });
    check(a.box.length === 4 && bpx.box.length === 4 && a.box.every(Number.isFinite), `no arm box: ${a.box} ${bpx.box}`);
    const box = unionBox(a.box, bpx.box, a.width, a.height);
    const share = changedShare(a, bpx, box);
    figure('arm_region_px', `${box.join(',')}`);
    figure('arm_region_changed_share', share);
    check(share > 0.02, `the arm's region changed on ${(share * 100).toFixed(2)} % of its pixels from 10 s to ${seekT} s`);
    // Play at 20x.
    await page.selectOption('#replay-speed', '20');
    await sleep(300);
    await page.click('#replay-play');
    const tA = Number(await bodyData(page, 't'));
    const w0 = Date.now();
    await sleep(3000);
    const tB = Number(await bodyData(page, 't'));
    const rate = (tB - tA) / ((Date.now() - w0) / 1000);
    figure('replay_rate_at_speed_20', rate, 's/s');
    check(rate > 10, `at speed 20 the replay advanced ${rate.toFixed(2)} s per second`);
    const [slider, tNow] = (await page.evaluate(() => [document.getElementById('replay-slider').value, document.body.dataset.t])).map(Number);
    figure('slider_minus_t', slider - tNow, 's');
    check(Math.abs(slider - tNow) < 2.5, `the slider (${slider}) does not follow t (${tNow})`);
    const bad = badMessages(messages);
    check(!bad.length, `console: ${bad.map((m) => `${m.type}: ${m.text}`).join('\n')}`);
    figure('console_messages_bad', bad.length);
  } finally {
    await b.close();
  }
  const code = await server.stop();
  check(code === 0 || code === null, `hmi replay exited ${code} on SIGTERM:\n${server.output()}`);
}

async function live(o, name, { proxy } = {}) {
  const plant = await startPlant(o.mla, SCENARIO);
  const ports = { ...plant.ports };
  let px = null;
  if (proxy) {
    px = await startProxy(plant.ports.totalStation, proxy);
    ports.totalStation = px.address;
  }
  const out = join(o.out, name);
  mkdirSync(out, { recursive: true });
  const ctrl = await startController(o.mla, SCENARIO, ports, out, { token: TOKEN, assets: o['hmi-assets'] });
  const es = new EventStream(ctrl.url);
  await es.until((s) => s.frame, 60, 'first frame');
  return { plant, ctrl, es, out, proxy: px };
}

async function caseAuth(o) {
  const { ctrl, es, plant } = await live(o, 'auth');
  const url = ctrl.url;
  check(es.frame.phase === 'parked', `starts in ${es.frame.phase}`);
  const body = JSON.stringify({ command: 'deploy' });
  const cmd = new URL('api/command', url);
  const tries = [
    ['no token', { 'Content-Type': 'application/json' }, 401],
    ['wrong token', { 'Content-Type': 'application/json', Authorization: 'Bearer not-the-token' }, 401],
    ['cross-origin', { 'Content-Type': 'application/json', Authorization: `Bearer ${TOKEN}`, Origin: 'http://evil.example' }, 403],
    ['text/plain', { 'Content-Type': 'text/plain', Authorization: `Bearer ${TOKEN}` }, 415],
  ];
  for (const [what, headers, want] of tries) {
    const before = es.events.length;
    const r = await request(cmd, { method: 'POST', headers, body });
    console.log(`${what}: HTTP ${r.status} ${r.body.trim()}`);
    check(r.status === want, `${what}: HTTP ${r.status}, not ${want}`);
    check(r.json && typeof r.json.error === 'string', `${what}: body ${r.body}`);
    const framesBefore = es.frames;
    await es.until((s) => s.frames >= framesBefore + 3, 10, 'three frames');
    check(es.frame.phase === 'parked', `after ${what}: phase ${es.frame.phase}`);
    check(es.events.length === before, `after ${what}: new events ${JSON.stringify(es.events.slice(before))}`);
  }
  // Six quick commands (all refused in parked: resume needs stopped): the sixth is rate limited.
  await sleep(1200);
  const before = es.events.length;
  const statuses = [];
  for (let i = 0; i < 6; i++) {
    statuses.push((await postJson(url, 'api/command', { command: 'resume' }, TOKEN)).status);
  }
  figure('six_quick_commands', statuses.join(','));
  check(statuses.includes(429), `six commands in a burst, no 429: ${statuses}`);
  check(statuses.slice(0, 5).every((s) => s === 200), `the first five: ${statuses}`);
  const framesBefore = es.frames;
  await es.until((s) => s.frames >= framesBefore + 3, 10, 'three frames');
  check(es.frame.phase === 'parked', `after the burst: phase ${es.frame.phase}`);
  const fresh = es.events.slice(before).filter((e) => /phase|command/.test(e.what) && /->/.test(e.what));
  check(!fresh.length, `after the burst: ${JSON.stringify(fresh)}`);
  es.close();
  // Off loopback without a token: refused at start, naming the flag.
  const open = new Proc(o.mla, ['control', '--scenario', SCENARIO, '--modbus', plant.ports.modbus,
    '--total-station', plant.ports.totalStation, '--imu', plant.ports.imu, '--time-scale', String(K),
    '--no-real-time', '--out', join(o.out, 'auth-open'), '--hmi', '0.0.0.0:0'], 'open controller');
  const code = await open.wait(30);
  figure('open_controller_exit', code);
  check(code !== 0, 'a controller on 0.0.0.0 without a token started');
  check(open.lines.some((l) => l.includes('--hmi-token')), `its message does not name --hmi-token:\n${open.output()}`);
  console.log(`open controller: ${open.lines.find((l) => l.includes('--hmi-token'))}`);
  await ctrl.proc.stop();
}

// The controller's story for a failure message: its last events, and its missed deadlines (an
// overloaded machine: the arm stops on its own).
function explain(es) {
  const misses = es.events.filter((e) => /deadline misses/.test(e.what)).length;
  const tail = es.events.slice(-8).map((e) => `  ${e.t_s.toFixed(2)} ${e.what}`).join('\n');
  return `the controller's last events:\n${tail}${misses ? `\n${misses} deadline-miss faults: the machine is overloaded (try a lower MLA_HIL_TIME_SCALE)` : ''}`;
}

async function openLivePage(url) {
  const b = await openBrowser();
  await b.page.goto(`${url}#token=${TOKEN}`);
  await waitReady(b.page);
  return b;
}

async function caseConnection(o) {
  const { ctrl, es, out, plant } = await live(o, 'connection');
  const b = await openLivePage(ctrl.url);
  const page = b.page;
  const w0 = Date.now();
  const mark = async (what) => console.log(`${what}: t = ${await bodyData(page, 't')} s, wall ${((Date.now() - w0) / 1000).toFixed(1)} s`);
  try {
    const budget = 60 + 400 / K;
    await command(page, 'deploy');
    await waitPhase(page, ['pursuit', 'approach'], budget);
    await mark('pursuit');
    await command(page, 'approach');
    await page.waitForFunction(() => !document.querySelector('[data-command="connect"]').disabled
      || ['stopping', 'stopped'].includes(document.body.dataset.phase), null, { timeout: budget * 1000 })
      .catch(() => { throw new Error(`no ready_to_flange within ${budget} s`); });
    check(await bodyData(page, 'phase') === 'approach', `waiting for ready_to_flange, the arm stopped (${await bodyData(page, 'phase')})`);
    await mark('ready to flange');
    await command(page, 'connect');
    await waitPhase(page, 'clamped', budget);
    await mark('clamped');
    await command(page, 'disconnect');
    await waitPhase(page, ['disconnecting', 'returning', 'parked'], budget);
    await mark('disconnecting');
    const code = await ctrl.proc.wait(budget);
    await mark('controller exited');
    check(code === 0, `the controller exited ${code}:\n${ctrl.proc.output()}`);
    const m = JSON.parse(readFileSync(join(out, 'metrics.json'), 'utf8'));
    figure('connected', m.connected);
    figure('final_phase', m.final_phase);
    figure('wall_s', (Date.now() - w0) / 1000, 's');
    check(m.connected === true, `metrics: connected ${m.connected}`);
    check(m.final_phase === 'parked', `metrics: final phase ${m.final_phase}`);
    const bad = badMessages(b.messages).filter((x) => !/Failed to load resource|ERR_|EventSource/.test(x.text));
    check(!bad.length, `console: ${bad.map((x) => `${x.type}: ${x.text}`).join('\n')}`);
  } catch (e) {
    throw new Error(`${e.message}\n${explain(es)}`);
  } finally {
    es.close();
    await b.close();
  }
  const plantCode = await plant.proc.wait(30).catch(() => null);
  figure('plant_exit', plantCode === null ? 'still running after 30 s' : plantCode);
}

async function caseEstop(o) {
  const { ctrl, es } = await live(o, 'estop');
  const b = await openLivePage(ctrl.url);
  const page = b.page;
  try {
    const cycle = (await request(new URL('api/scene', ctrl.url))).json.cycle_s;
    await command(page, 'deploy');
    await waitPhase(page, 'deploying', 30);
    await sleep(1000);
    check(await bodyData(page, 'phase') === 'deploying', `not deploying before the e-stop: ${await bodyData(page, 'phase')}`);
    await page.evaluate(() => { delete document.getElementById('command-status').dataset.command; });
    const w0 = Date.now();
    await page.click('#estop');
    check(await page.locator('#confirm').isHidden(), 'the e-stop asked for a confirmation');
    const r = await commandResult(page, 'emergency_stop');
    console.log(`emergency_stop: ${r.text}`);
    check(r.result === 'accepted', `emergency_stop: ${r.text}`);
    const received = Number(r.receivedT);
    await es.until((s) => s.events.some((e) => /-> stopping/.test(e.what) && e.t_s >= received - 1), 10, '-> stopping');
    const stopT = es.events.find((e) => /-> stopping/.test(e.what) && e.t_s >= received - 1).t_s;
    figure('received_t_s', received, 's');
    figure('stopping_t_s', stopT, 's');
    figure('stop_minus_received', stopT - received, 's');
    figure('limit_2_cycles', 2 * cycle, 's');
    // The event log names where the command came from.
    check(es.events.some((e) => e.what === "command emergency-stop (operator's screen)" && Math.abs(e.t_s - stopT) < 1e-9),
      "no event 'command emergency-stop (operator's screen)' at the stop");
    check(stopT - received <= 2 * cycle + 1e-9 && stopT >= received - 1e-9,
      `-> stopping at ${stopT} s, the command received at ${received} s`);
    await waitPhase(page, ['stopping', 'stopped'], 10);
    figure('page_shows_stop_after', (Date.now() - w0) / 1000, 's');
    console.log(`page phase: ${await page.textContent('#hdr-phase')}`);
  } catch (e) {
    throw new Error(`${e.message}\n${explain(es)}`);
  } finally {
    es.close();
    await b.close();
  }
  await ctrl.proc.stop();
}

async function caseDropout(o) {
  const { ctrl, es, proxy } = await live(o, 'dropout', { proxy: 'drop' });
  const b = await openLivePage(ctrl.url);
  const page = b.page;
  try {
    check(await page.locator('#alarm-banner').isHidden(), `an alarm before the dropout: ${await page.textContent('#alarm-banner')}`);
    await command(page, 'deploy');
    await waitPhase(page, 'pursuit', 60 + 300 / K);
    const w0 = Date.now();
    proxy.proc.child.kill('SIGUSR1');
    const sensorSeen = page.waitForFunction(() => {
      const r = document.querySelector('#sensors tr[data-sensor="total_station"]');
      return r && r.dataset.status && r.dataset.status !== 'ok';
    }, null, { timeout: 10000, polling: 20 }).then(() => (Date.now() - w0) / 1000, () => null);
    const bannerSeen = page.waitForFunction(() => {
      const ban = document.getElementById('alarm-banner');
      return !ban.hidden && /total.station/i.test(ban.textContent);
    }, null, { timeout: 10000, polling: 20 }).then(() => (Date.now() - w0) / 1000, () => null);
    const [sensorS, bannerS] = await Promise.all([sensorSeen, bannerSeen]);
    const status = await page.getAttribute('#sensors tr[data-sensor="total_station"]', 'data-status');
    figure('sensor_panel_after_dropout', sensorS === null ? 'not within 10 s' : sensorS, 's');
    figure('total_station_status', status);
    figure('banner_after_dropout', bannerS === null ? 'not within 10 s' : bannerS, 's');
    console.log(`banner: ${await page.textContent('#alarm-banner')}`);
    console.log(`alarm list: ${JSON.stringify(es.frame.alarms)}`);
    check(sensorS !== null, 'the sensors panel still shows total_station ok 10 s after the dropout');
    check(bannerS !== null, `no total_station alarm in the banner within 10 s (the server's alarm list: ${JSON.stringify(es.frame.alarms)})`);
    check(bannerS <= 1.0, `the banner showed the alarm ${bannerS.toFixed(3)} s after the dropout`);
  } catch (e) {
    throw new Error(`${e.message}\n${explain(es)}`);
  } finally {
    es.close();
    await b.close();
  }
  await ctrl.proc.stop();
}

const CASES = { replay: caseReplay, auth: caseAuth, connection: caseConnection, estop: caseEstop, dropout: caseDropout };
const LIMIT_S = { replay: 300, auth: 300, connection: 240 + 1200 / K, estop: 300, dropout: 300 + 300 / K };

async function main() {
  let o;
  try {
    o = parseArgs(process.argv.slice(2));
  } catch (e) {
    console.error(`${e.message}\nusage: node tests/hmi/hmi_test.mjs --mla MLA --out DIR --case ${Object.keys(CASES).join('|')} [--hmi-assets DIR]`);
    process.exit(2);
  }
  const run = CASES[o.case];
  if (!run) {
    console.error(`unknown case ${o.case}: ${Object.keys(CASES).join(', ')}`);
    process.exit(2);
  }
  mkdirSync(o.out, { recursive: true });
  const limit = LIMIT_S[o.case];
  let timer;
  const watchdog = new Promise((_, rej) => { timer = setTimeout(() => rej(new Error(`case ${o.case}: over its ${limit} s`)), limit * 1000); });
  const onSignal = async () => { await killAll(); process.exit(130); };
  process.on('SIGINT', onSignal);
  process.on('SIGTERM', onSignal);
  const t0 = Date.now();
  let failed = null;
  try {
    await Promise.race([run(o), watchdog]);
  } catch (e) {
    failed = e;
  }
  clearTimeout(timer);
  await killAll();
  const s = ((Date.now() - t0) / 1000).toFixed(1);
  writeFileSync(join(o.out, `hmi_${o.case}.result`), failed ? `FAIL ${failed.message}\n` : 'PASS\n');
  if (failed) {
    console.error(`FAIL hmi ${o.case} (${s} s): ${failed.stack || failed.message}`);
    process.exit(1);
  }
  console.log(`PASS hmi ${o.case} (${s} s)`);
  process.exit(0);
}

main();
