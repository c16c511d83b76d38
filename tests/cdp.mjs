// Headless Chromium driven through the Chrome DevTools Protocol (Node's WebSocket), for the
// page's scripted tests (web_interact.mjs, web_sound.mjs): one page opened at `url`, its
// JavaScript evaluated, waits on its log, keys typed. Every failure ends the process with
// "FAILED: why" and status 1; a hang guard ends it after `guardMs`.
import { spawn } from 'node:child_process';
import path from 'node:path';

export async function openPage(browser, url, work, { flags = [], guardMs = 150000, downloads = null } = {}) {
  const args = ['--headless=new', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--no-first-run', '--disable-quic', `--user-data-dir=${path.join(work, 'profile')}`,
    '--window-size=800,700', '--remote-debugging-port=0', ...flags, 'about:blank'];
  if (process.getuid() === 0) args.unshift('--no-sandbox');
  const chrome = spawn(browser, args, { stdio: ['ignore', 'ignore', 'pipe'] });
  const fail = (why) => {
    console.log(`FAILED: ${why}`);
    chrome.kill();
    process.exit(1);
  };
  const guard = setTimeout(() => fail('the page did not get through every step (hang guard)'), guardMs);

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
  const send = (method, params = {}, sessionId) => {
    const id = ++next;
    socket.send(JSON.stringify({ id, method, params, sessionId }));
    return new Promise((resolve) => waiting.set(id, (m) => m.error ? fail(`${method}: ${m.error.message}`) : resolve(m.result)));
  };
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

  if (downloads) await send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads });
  const { targetId } = await send('Target.createTarget', { url });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  // The value of a JavaScript expression in the page (awaited when it is a promise).
  const page = (expression) => send('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true }, sessionId)
    .then((r) => r.result.value);
  const log = () => page("document.getElementById('log').textContent");
  const until = async (what, expression) => {
    for (let i = 0; i < 200; ++i) {
      if (await page(expression)) return;
      await sleep(250);
    }
    fail(`${what}; the page's log: ${await log()}`);
  };
  const logHas = (text) => `document.getElementById('log').textContent.includes(${JSON.stringify(text)})`;
  const key = async (text) => {
    const code = text.toUpperCase().charCodeAt(0);
    for (const type of ['keyDown', 'keyUp'])
      await send('Input.dispatchKeyEvent', { type, text: type === 'keyDown' ? text : undefined, key: text,
        windowsVirtualKeyCode: code, modifiers: text !== text.toLowerCase() ? 8 : 0 }, sessionId);
  };
  const close = () => {
    clearTimeout(guard);
    chrome.kill();
  };
  return { page, log, until, logHas, key, sleep, fail, close };
}
