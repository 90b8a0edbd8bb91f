// A minimal Chrome DevTools Protocol client over --remote-debugging-pipe (no WebSocket, no npm package): Chromium
// reads commands from file descriptor 3 and writes replies and events to descriptor 4, each message one JSON text
// ended by a NUL byte (the protocol's pipe transport). Enough to load a page, evaluate script, collect console
// errors and take screenshots.
'use strict';
const { spawn } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');

// The flags Debian's Chromium needs headless in a closed sandbox as root: no GPU, no background connections.
const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
                        '--disable-background-networking', '--disable-component-update', '--disable-sync',
                        '--disable-default-apps', '--disable-extensions', '--mute-audio', '--hide-scrollbars',
                        '--remote-debugging-pipe'];

class Browser {
  static async launch(executable, { timeoutMs = 60000 } = {}) {
    const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'wbl-chromium-'));
    const proc = spawn(executable, [...CHROMIUM_FLAGS, '--user-data-dir=' + profile, 'about:blank'],
                       { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
    const b = new Browser(proc, profile, timeoutMs);
    await b.send('Browser.getVersion');
    return b;
  }

  constructor(proc, profile, timeoutMs) {
    this.proc = proc;
    this.profile = profile;
    this.timeoutMs = timeoutMs;
    this.nextId = 1;
    this.pending = new Map();
    this.listeners = [];
    this.stderr = '';
    this.buffer = Buffer.alloc(0);
    proc.stderr.on('data', (d) => { this.stderr = (this.stderr + d.toString()).slice(-4000); });
    proc.stdio[4].on('data', (chunk) => this._receive(chunk));
    proc.on('exit', (code) => {
      for (const { reject } of this.pending.values()) reject(new Error('chromium exited (' + code + '): ' + this.stderr));
      this.pending.clear();
    });
  }

  _receive(chunk) {
    this.buffer = Buffer.concat([this.buffer, chunk]);
    let end;
    while ((end = this.buffer.indexOf(0)) >= 0) {
      const msg = JSON.parse(this.buffer.subarray(0, end).toString('utf8'));
      this.buffer = this.buffer.subarray(end + 1);
      if (msg.id !== undefined && this.pending.has(msg.id)) {
        const { resolve, reject, method } = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        if (msg.error) reject(new Error(method + ': ' + msg.error.message));
        else resolve(msg.result);
      } else if (msg.method) {
        for (const l of this.listeners) l(msg);
      }
    }
  }

  /// One protocol command; `sessionId` addresses a page target (flat sessions).
  send(method, params = {}, sessionId = undefined) {
    const id = this.nextId++;
    const msg = { id, method, params };
    if (sessionId) msg.sessionId = sessionId;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.pending.delete(id);
        reject(new Error(method + ': no answer in ' + this.timeoutMs + ' ms'));
      }, this.timeoutMs);
      this.pending.set(id, { method,
                             resolve: (r) => { clearTimeout(timer); resolve(r); },
                             reject: (e) => { clearTimeout(timer); reject(e); } });
      this.proc.stdio[3].write(JSON.stringify(msg) + '\0');
    });
  }

  on(listener) { this.listeners.push(listener); }

  /// A new page of `width` x `height` CSS pixels at device scale 1; returns its session.
  async newPage(width, height) {
    const { targetId } = await this.send('Target.createTarget', { url: 'about:blank' });
    const { sessionId } = await this.send('Target.attachToTarget', { targetId, flatten: true });
    const page = new Page(this, sessionId);
    for (const domain of ['Page', 'Runtime', 'Log', 'Network']) await page.send(domain + '.enable');
    await page.send('Emulation.setDeviceMetricsOverride', { width, height, deviceScaleFactor: 1, mobile: false });
    return page;
  }

  async close() {
    try { await this.send('Browser.close'); } catch (e) { /* already gone */ }
    await new Promise((r) => (this.proc.exitCode !== null ? r() : this.proc.once('exit', r)));
    fs.rmSync(this.profile, { recursive: true, force: true });
  }
}

class Page {
  constructor(browser, sessionId) {
    this.browser = browser;
    this.sessionId = sessionId;
    this.errors = [];    // console errors, uncaught exceptions, failed loads
    this.requests = [];  // every URL the page asked for
    browser.on((m) => {
      if (m.sessionId !== sessionId) return;
      const p = m.params;
      if (m.method === 'Runtime.consoleAPICalled' && (p.type === 'error' || p.type === 'assert')) {
        this.errors.push('console.' + p.type + ': ' + p.args.map((a) => a.value ?? a.description).join(' '));
      } else if (m.method === 'Runtime.exceptionThrown') {
        const d = p.exceptionDetails;
        this.errors.push('exception: ' + (d.exception ? d.exception.description : d.text) + ' at line ' + d.lineNumber);
      } else if (m.method === 'Log.entryAdded' && p.entry.level === 'error') {
        this.errors.push('log: ' + p.entry.text + (p.entry.url ? ' (' + p.entry.url + ')' : ''));
      } else if (m.method === 'Network.requestWillBeSent') {
        this.requests.push(p.request.url);
      } else if (m.method === 'Network.loadingFailed') {
        this.errors.push('load failed: ' + p.errorText);
      }
    });
  }

  send(method, params = {}) { return this.browser.send(method, params, this.sessionId); }

  /// Navigates and waits for the load event.
  async goto(url) {
    const loaded = new Promise((resolve) => {
      const l = (m) => { if (m.sessionId === this.sessionId && m.method === 'Page.loadEventFired') resolve(); };
      this.browser.on(l);
    });
    const r = await this.send('Page.navigate', { url });
    if (r.errorText) throw new Error('navigate ' + url + ': ' + r.errorText);
    await loaded;
  }

  /// The value of a script expression (awaited if it is a promise).
  async evaluate(expression) {
    const r = await this.send('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true });
    if (r.exceptionDetails) {
      throw new Error('evaluate ' + expression + ': ' +
                      (r.exceptionDetails.exception ? r.exceptionDetails.exception.description : r.exceptionDetails.text));
    }
    return r.result.value;
  }

  /// PNG of the viewport as a Buffer.
  async screenshot() {
    const r = await this.send('Page.captureScreenshot', { format: 'png' });
    return Buffer.from(r.data, 'base64');
  }
}

module.exports = { Browser };
