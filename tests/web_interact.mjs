// The page driven as a user would, through the Chrome DevTools Protocol (run by
// check_web.py): drop an OBJ with its .mtl on the canvas, then E (the ramp editor), r (a
// colour nudge), W (write the spec) and S (a screenshot); the spec and the PNG must arrive
// as downloads. Exits 1 naming the step that failed.
// usage: node --experimental-websocket web_interact.mjs CHROMIUM PAGE_URL WORK_DIR
import fs from 'node:fs';
import path from 'node:path';
import { openPage } from './cdp.mjs';

const [browser, url, work] = process.argv.slice(2);
const downloads = path.join(work, 'downloads');
fs.mkdirSync(downloads, { recursive: true });
const { page, until, logHas, key, sleep, fail, close } = await openPage(browser, url, work, { downloads });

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

close();
process.exit(0);
