// The page driven as a user would, through the Chrome DevTools Protocol (run by
// check_web.py): drop an OBJ with its .mtl on the canvas, then E (the ramp editor), r (a
// colour nudge), W (write the spec) and S (a screenshot); the spec and the PNG must arrive
// as downloads. Exits 1 naming the step that failed.
// usage: node --experimental-websocket web_interact.mjs CHROMIUM PAGE_URL WORK_DIR
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const [browser, url, work] = process.argv.slice(2);
const downloads = path.join(work, 'downloads');
fs.mkdirSync(downloads, { recursive: true });

const args = ['--headless=new', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--no-first-run', '--disable-quic', `--user-data-dir=${path.join(work, 'profile')}`,
  '--window-size=800,700', '--remote-debugging-port=0', 'about:blank'];
if (process.getuid() === 0) args.unshift('--no-sandbox');
const chrome = spawn(browser, args, { stdio: ['ignore', 'ignore', 'pipe'] });
function fail(why) {
  console.log(`FAILED: ${why}`);
  chrome.kill();
  process.exit(1);
}
const guard = setTimeout(() => fail('the page did not get through every step (hang guard)'), 150000);

const endpoint = await new Promise((resolve) => {
  let text = '';
  chrome.stderr.on('data', (d) => {
    text += d;
    const m = /DevTools listening on (ws:\S+)/.exec(text);
    if (m) resolve(m[1]);
  });
});
const socket = new WebSocket(endpoint);
await new Promise((resolve) => socket.addEventListener('open', resolve));
let next = 0;
const waiting = new Map();
socket.addEventListener('message', (e) => {
  const m = JSON.parse(e.data);
  if (m.id && waiting.has(m.id)) waiting.get(m.id)(m), waiting.delete(m.id);
});
function send(method, params = {}, sessionId) {
  const id = ++next;
  socket.send(JSON.stringify({ id, method, params, sessionId }));
  return new Promise((resolve) => waiting.set(id, (m) => m.error ? fail(`${method}: ${m.error.message}`) : resolve(m.result)));
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

await send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads });
const { targetId } = await send('Target.createTarget', { url });
const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
const page = (expression) => send('Runtime.evaluate', { expression, returnByValue: true }, sessionId)
  .then((r) => r.result.value);
async function until(what, expression) {
  for (let i = 0; i < 200; ++i) {
    if (await page(expression)) return;
    await sleep(250);
  }
  fail(`${what}; the page's log: ${await page("document.getElementById('log').textContent")}`);
}
const logHas = (text) => `document.getElementById('log').textContent.includes(${JSON.stringify(text)})`;
async function key(text) {
  const code = text.toUpperCase().charCodeAt(0);
  for (const type of ['keyDown', 'keyUp'])
    await send('Input.dispatchKeyEvent', { type, text: type === 'keyDown' ? text : undefined, key: text,
      windowsVirtualKeyCode: code, modifiers: text !== text.toLowerCase() ? 8 : 0 }, sessionId);
}

await until('the demo never started', logHas('mode13 demo: showing'));

// A drop of two files, as a file manager gives them: the OBJ names its .mtl.
await page(`(() => {
  const obj = 'mtllib box.mtl\\nusemtl blue\\nv -1 -1 0\\nv 1 -1 0\\nv 1 1 0\\nv -1 1 0\\nf 1 2 3 4\\n';
  const mtl = 'newmtl blue\\nKd 0.1 0.2 0.9\\n';
  const dt = new DataTransfer();
  dt.items.add(new File([mtl], 'box.mtl'));
  dt.items.add(new File([obj], 'box.obj'));
  document.getElementById('canvas').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
})()`);
await until('the dropped OBJ was not loaded', logHas('loaded /.glfw_dropped_files/box.obj'));
console.log('drop: loaded box.obj (with box.mtl)');

for (const k of ['e', 'r', 'W']) await key(k);
await until('W wrote no spec', logHas('wrote mode13-palette.toml'));
const spec = path.join(downloads, 'mode13-palette.toml');
for (let i = 0; i < 100 && !fs.existsSync(spec); ++i) await sleep(100);
if (!fs.existsSync(spec)) fail('the ramp spec was not downloaded');
const text = fs.readFileSync(spec, 'utf8');
if (!text.includes('[[ramp]]')) fail(`the download is no ramp spec: ${text.slice(0, 200)}`);
console.log(`W: downloaded mode13-palette.toml (${text.length} bytes)`);

await key('S');
await until('S took no screenshot', logHas('screenshot: /mode13-0000.png'));
const shot = path.join(downloads, 'mode13-0000.png');
for (let i = 0; i < 100 && !fs.existsSync(shot); ++i) await sleep(100);
if (!fs.existsSync(shot) || fs.readFileSync(shot).subarray(1, 4).toString() !== 'PNG')
  fail('the screenshot was not downloaded as a PNG');
console.log(`S: downloaded mode13-0000.png (${fs.statSync(shot).size} bytes)`);

clearTimeout(guard);
chrome.kill();
process.exit(0);
