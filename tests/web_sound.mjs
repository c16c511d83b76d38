// The page's music (run by check_web.py): the example demo asks for a click or a key (a
// browser lets a page make sound only after one), and with a key its module plays through
// Web Audio. The decoded sound must be the WAV's samples exactly, at 48 kHz (WAV: `mode13
// music MODULE --out`, as the native build renders it), and the frame shown must follow the
// AudioContext's time: held while the context is suspended (though the page's clock runs
// on), equal to the frame for the sound's position, moving again once resumed. Exits 1
// naming the step that failed.
// usage: node --experimental-websocket web_sound.mjs CHROMIUM PAGE_URL WORK_DIR WAV RATE
import fs from 'node:fs';
import { openPage } from './cdp.mjs';

const [browser, url, work, wavPath, rateText] = process.argv.slice(2);
const rate = Number(rateText);  // the demo's frames a second
const kMusicRate = 48000;
const { page, until, logHas, key, sleep, fail, close } = await openPage(browser, url, work);

await until('the page never asked for a click or a key', logHas('click the page or press a key for the music'));
const asked = await page('Module.mode13Frame');
await key('x');  // a key the demo does nothing with
await until('a key did not start the music', logHas('the music plays, through Web Audio'));
const joined = await page('Module.mode13Sound.offset');
if (!(joined >= Math.ceil(asked * kMusicRate / rate)))
  fail(`the music joined at sample ${joined}, not at the frame the demo had reached (${asked} or later)`);
console.log(`gesture: the page asked at frame ${asked}; with a key the music joined at sample ${joined}`);

// The WAV's samples (a 44-byte header: mode13 music writes no other chunk).
const wav = fs.readFileSync(wavPath);
const want = new Int16Array(wav.buffer.slice(wav.byteOffset + 44, wav.byteOffset + wav.length));
const compared = Math.min(want.length / 2, 2 * kMusicRate);
const got = await page(`(() => {
  const b = Module.mode13Sound.buffer, n = Math.min(b.length, ${compared});
  const l = b.getChannelData(0), r = b.getChannelData(1), out = new Array(2 * n);
  for (let i = 0; i < n; ++i) out[2 * i] = Math.round(l[i] * 32768), out[2 * i + 1] = Math.round(r[i] * 32768);
  return { rate: b.sampleRate, length: b.length, channels: b.numberOfChannels, samples: out };
})()`);
if (got.rate !== kMusicRate || got.channels !== 2 || got.length !== want.length / 2)
  fail(`the decoded sound is ${got.channels} channels of ${got.length} frames at ${got.rate} Hz, ` +
       `not 2 of ${want.length / 2} at ${kMusicRate}`);
let differ = 0;
for (let i = 0; i < 2 * compared; ++i) differ += got.samples[i] !== want[i];
let loud = 0;
for (let i = 0; i < 2 * compared; ++i) loud += want[i] !== 0;
if (loud === 0) fail('the WAV is silent where it is compared');
if (differ) fail(`${differ} of the first ${2 * compared} decoded samples differ from the WAV's`);
console.log(`sound: the page decoded ${got.length} sample frames at ${got.rate} Hz, the first ${compared} ` +
            `the WAV's exactly`);

// The sound's position, as WebSound::position() has it.
const position = `(() => { const s = Module.mode13Sound;
  return s.source ? s.offset + Math.max(0, Math.floor((s.ctx.currentTime - s.startedAt) * s.rate)) : s.offset; })()`;
await sleep(500);
await page('Module.mode13Sound.ctx.suspend()');
await sleep(1000);
const held = await page('Module.mode13Frame');
const at = await page(position);
await sleep(1000);
const still = await page('Module.mode13Frame');
if (still !== held) fail(`with the AudioContext suspended the frame moved on, from ${held} to ${still}`);
const expected = Math.floor(at * rate / kMusicRate);
if (held !== expected) fail(`the frame shown is ${held}, the sound's position ${at} is frame ${expected}`);
await page('Module.mode13Sound.ctx.resume()');
await sleep(1000);
const moved = await page('Module.mode13Frame');
if (!(moved > held)) fail(`with the AudioContext running again the frame stayed at ${held} (${moved})`);
console.log(`clock: suspended at sample ${at}, the page held frame ${held} for 1 s; resumed, it moved to ${moved}`);

close();
process.exit(0);
