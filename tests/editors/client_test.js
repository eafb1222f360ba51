// The client of the VS Code extension (editors/vscode/client) under plain Node, with the
// `vscode` API and `vscode-languageclient/node` replaced by recording stand-ins: how it starts
// the server, which commands it registers, and what each command sends and shows for the
// answers the server's custom requests are specified to give (docs/editors.md). No server runs
// here; tests/editors/nvim_roundtrip.lua talks to the real one.
//
//   node tests/editors/client_test.js
'use strict';

const assert = require('assert');
const Module = require('module');
const path = require('path');

const root = path.resolve(__dirname, '..', '..');
const clientDir = path.join(root, 'editors', 'vscode', 'client');
const render = require(path.join(clientDir, 'render.js'));

let checks = 0;
const failures = [];
const results = [];
async function test(name, body) {
  try {
    await body();
    results.push(`ok: ${name}`);
  } catch (error) {
    failures.push(`${name}: ${error && error.stack ? error.stack : error}`);
  }
}
const equal = (actual, expected, what) => {
  checks += 1;
  assert.deepStrictEqual(actual, expected, what);
};
const ok = (value, what) => {
  checks += 1;
  assert.ok(value, what);
};
const tick = () => new Promise((resolve) => setImmediate(resolve));

// ---- the stand-ins ----
class Uri {
  constructor(text) {
    this.text = text;
    this.fsPath = decodeURIComponent(text.replace(/^file:\/\//, ''));
    this.scheme = text.split(':')[0];
  }
  toString() {
    return this.text;
  }
  static parse(text) {
    return new Uri(text);
  }
  static file(fsPath) {
    return new Uri(`file://${fsPath}`);
  }
}

function makeEvent() {
  const listeners = [];
  const event = (listener) => {
    listeners.push(listener);
    return { dispose() {} };
  };
  event.fire = (...args) => listeners.map((listener) => listener(...args));
  return event;
}

const world = {
  settings: { 'lightrocks.path': 'lightrocks', 'lightrocks.workcell': '' },
  folders: [{ uri: Uri.file('/ws') }],
  activeTextEditor: undefined,
  information: [],
  errors: [],
  channels: new Map(),
  panels: [],
  quickPicks: [],
  shownDocuments: [],
  clients: [],
  respond: () => null,
};

const onDidChangeConfiguration = makeEvent();
const onDidSaveTextDocument = makeEvent();

const vscode = {
  Uri,
  ViewColumn: { Active: -1, Beside: -2, One: 1 },
  ProgressLocation: { SourceControl: 1, Window: 10, Notification: 15 },
  TextEditorRevealType: { Default: 0, InCenter: 1, InCenterIfOutsideViewport: 2, AtTop: 3 },
  window: {
    get activeTextEditor() {
      return world.activeTextEditor;
    },
    createOutputChannel(name) {
      const channel = {
        name,
        lines: [],
        shown: 0,
        append(text) { this.lines.push(text); },
        appendLine(text) { this.lines.push(text); },
        clear() { this.lines = []; },
        show() { this.shown += 1; },
        dispose() {},
      };
      world.channels.set(name, channel);
      return channel;
    },
    showInformationMessage(text) {
      world.information.push(text);
      return Promise.resolve(undefined);
    },
    showErrorMessage(text) {
      world.errors.push(text);
      return Promise.resolve(undefined);
    },
    withProgress(_options, task) {
      return task({ report() {} }, { isCancellationRequested: false, onCancellationRequested: () => ({ dispose() {} }) });
    },
    createWebviewPanel(viewType, title, showOptions, options) {
      const onDidDispose = makeEvent();
      const panel = {
        viewType,
        title,
        showOptions,
        options,
        revealed: 0,
        webview: { html: '', cspSource: 'vscode-webview://stand-in' },
        reveal() { this.revealed += 1; },
        onDidDispose,
        dispose() { onDidDispose.fire(); },
      };
      world.panels.push(panel);
      return panel;
    },
    createQuickPick() {
      const pick = {
        items: [],
        activeItems: [],
        selectedItems: [],
        shown: false,
        hidden: false,
        onDidChangeActive: makeEvent(),
        onDidAccept: makeEvent(),
        onDidHide: makeEvent(),
        show() { this.shown = true; },
        hide() { this.hidden = true; this.onDidHide.fire(); },
        dispose() {},
      };
      world.quickPicks.push(pick);
      return pick;
    },
    showTextDocument(document, options) {
      world.shownDocuments.push({ uri: document.uri.toString(), options });
      return Promise.resolve({ revealRange() {} });
    },
  },
  workspace: {
    get workspaceFolders() {
      return world.folders;
    },
    getConfiguration(section) {
      return { get: (key, fallback) => (world.settings[`${section}.${key}`] !== undefined ? world.settings[`${section}.${key}`] : fallback) };
    },
    onDidChangeConfiguration,
    onDidSaveTextDocument,
    createFileSystemWatcher(glob) {
      return { glob, disposed: false, dispose() { this.disposed = true; } };
    },
    asRelativePath(uri) {
      const fsPath = typeof uri === 'string' ? uri : uri.fsPath;
      return fsPath.startsWith('/ws/') ? fsPath.slice(4) : fsPath;
    },
    openTextDocument(uri) {
      return Promise.resolve({ uri });
    },
  },
  commands: {
    registered: new Map(),
    registerCommand(id, handler) {
      vscode.commands.registered.set(id, handler);
      return { dispose() {} };
    },
    executeCommand() {
      return Promise.resolve();
    },
  },
};

class LanguageClient {
  constructor(id, name, serverOptions, clientOptions) {
    Object.assign(this, { id, name, serverOptions, clientOptions, running: false, stopped: false, requests: [], notifications: [] });
    this.code2ProtocolConverter = { asUri: (uri) => uri.toString() };
    this.protocol2CodeConverter = { asUri: (text) => Uri.parse(text), asRange: (range) => ({ converted: range }) };
    world.clients.push(this);
  }
  start() {
    this.running = true;
    return Promise.resolve();
  }
  stop() {
    this.running = false;
    this.stopped = true;
    return Promise.resolve();
  }
  isRunning() {
    return this.running;
  }
  sendNotification(type, params) {
    this.notifications.push({ method: typeof type === 'string' ? type : type.method, params });
    return Promise.resolve();
  }
  sendRequest(type, params) {
    const method = typeof type === 'string' ? type : type.method;
    this.requests.push({ method, params });
    try {
      return Promise.resolve(world.respond(method, params));
    } catch (error) {
      return Promise.reject(error);
    }
  }
}
const languageClient = {
  LanguageClient,
  ExecuteCommandRequest: { type: { method: 'workspace/executeCommand' } },
  DidChangeConfigurationNotification: { type: { method: 'workspace/didChangeConfiguration' } },
};
const initializationOptions = (started) =>
  typeof started.clientOptions.initializationOptions === 'function'
    ? started.clientOptions.initializationOptions()
    : started.clientOptions.initializationOptions;

const load = Module._load;
Module._load = function (request, ...rest) {
  if (request === 'vscode') return vscode;
  if (request === 'vscode-languageclient/node') return languageClient;
  return load.call(this, request, ...rest);
};
const extension = require(path.join(clientDir, 'extension.js'));

const editorOn = (file, languageId, line, character) => ({
  document: { uri: Uri.file(file), languageId },
  selection: { active: { line, character } },
});
const client = () => world.clients[world.clients.length - 1];
const channel = () => world.channels.get('LightRocks');
const LANGUAGES = ['lightrocks-cd', 'lightrocks-action', 'lightrocks-skill', 'lightrocks-task', 'lightrocks-process', 'lightrocks-workcell'];

async function main() {
  const context = { subscriptions: [] };

  await test('activate starts `lightrocks lsp` over stdio for the six languages', async () => {
    await extension.activate(context);
    equal(world.clients.length, 1, 'one client');
    const started = client();
    equal(started.id, 'lightrocks', 'client id (the trace setting is lightrocks.trace.server)');
    equal(started.serverOptions, { command: 'lightrocks', args: ['lsp'] }, 'the server command, with no transport (no --stdio)');
    equal(initializationOptions(started), { workcell: '' }, 'initializationOptions');
    const selector = started.clientOptions.documentSelector;
    equal(
      selector,
      LANGUAGES.flatMap((language) => [{ scheme: 'file', language }, { scheme: 'untitled', language }]),
      'documentSelector',
    );
    ok(started.running, 'the client was started');
    equal(
      [...vscode.commands.registered.keys()].sort(),
      ['lightrocks.restartServer', 'lightrocks.showNetDiagram', 'lightrocks.showTrace', 'lightrocks.verifyProcess'],
      'registered commands',
    );
    ok(world.channels.has('LightRocks'), 'the output channel LightRocks');
  });

  await test('a changed lightrocks.workcell is sent to the running server; a changed lightrocks.path restarts it', async () => {
    const first = client();
    world.settings['lightrocks.workcell'] = 'models/cells/ScrewCell.workcell';
    await Promise.all(onDidChangeConfiguration.fire({ affectsConfiguration: (key) => key === 'lightrocks.workcell' }));
    equal(first.notifications.pop(), {
      method: 'workspace/didChangeConfiguration',
      params: { settings: { lightrocks: { workcell: '/ws/models/cells/ScrewCell.workcell' } } },
    }, 'didChangeConfiguration with the absolute workcell');
    equal(world.clients.length, 1, 'no restart for a new workcell');
    equal(initializationOptions(first), { workcell: '/ws/models/cells/ScrewCell.workcell' }, 'a restart by the client itself gets the new workcell too');

    world.settings['lightrocks.path'] = './build/cli/lightrocks';
    await Promise.all(onDidChangeConfiguration.fire({ affectsConfiguration: (key) => key === 'lightrocks.path' }));
    await tick();
    ok(first.stopped, 'the old client was stopped');
    equal(world.clients.length, 2, 'a new client');
    equal(initializationOptions(client()), { workcell: '/ws/models/cells/ScrewCell.workcell' }, 'the workcell, absolute');
    equal(client().serverOptions, { command: '/ws/build/cli/lightrocks', args: ['lsp'] }, 'a relative lightrocks.path from the workspace folder');
    ok(client().running, 'the new client runs');
    await Promise.all(onDidChangeConfiguration.fire({ affectsConfiguration: (key) => key === 'editor.fontSize' }));
    await tick();
    equal(world.clients.length, 2, 'another setting restarts nothing');
    equal(client().notifications.length, 0, 'and sends nothing');
  });

  await test('Show net diagram: the request at the cursor and the SVG in a webview', async () => {
    const svg = '<?xml version="1.0" encoding="UTF-8"?>\n<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n<!-- Generated -->\n<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50"><script>alert(1)</script><g class="node" onclick="steal()"><title>spin</title><text>spin</text></g><a href="javascript:alert(2)"><text>x</text></a></svg>';
    world.respond = (method) => (method === 'lightrocks/netDiagram' ? { model: 'assembly.screwing.Screwing', kind: 'skill', svg } : null);
    world.activeTextEditor = editorOn('/ws/models/assembly/screwing/Screwing.skill', 'lightrocks-skill', 11, 4);
    await vscode.commands.registered.get('lightrocks.showNetDiagram')();
    const request = client().requests.pop();
    equal(request, {
      method: 'lightrocks/netDiagram',
      params: { textDocument: { uri: 'file:///ws/models/assembly/screwing/Screwing.skill' }, position: { line: 11, character: 4 } },
    }, 'the request');
    equal(world.panels.length, 1, 'one panel');
    const panel = world.panels[0];
    equal(panel.title, 'assembly.screwing.Screwing', 'the panel is titled with the model');
    equal(panel.options.enableScripts, false, 'no scripts in the webview');
    const html = panel.webview.html;
    ok(/<meta http-equiv="Content-Security-Policy" content="default-src 'none';/.test(html), 'a CSP that allows nothing by default');
    ok(!/script-src/.test(html) && !/<script/i.test(html), 'no script allowed or present');
    ok(!/onclick|javascript:|<\?xml|<!DOCTYPE svg/i.test(html), 'no event handler, javascript: link, XML declaration or SVG doctype');
    ok(html.includes('<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50">') && html.includes('<text>spin</text>'), 'the SVG is inline');

    // Saved while the panel is open: asked again, the panel updated in place.
    world.respond = (method) => (method === 'lightrocks/netDiagram' ? { model: 'assembly.screwing.Screwing', kind: 'skill', svg: '<svg><text>regrasp</text></svg>' } : null);
    await Promise.all(onDidSaveTextDocument.fire({ languageId: 'lightrocks-skill' }));
    equal(client().requests.pop(), request, 'the same request again after a save');
    ok(panel.webview.html.includes('<text>regrasp</text>'), 'the panel shows the new diagram');
    await Promise.all(onDidSaveTextDocument.fire({ languageId: 'plaintext' }));
    equal(client().requests.length, 0, 'saving another kind of file asks nothing');

    // The same model again: the panel is revealed, not duplicated.
    await vscode.commands.registered.get('lightrocks.showNetDiagram')();
    client().requests.pop();
    equal(world.panels.length, 1, 'still one panel');
    ok(panel.revealed >= 1, 'the panel was revealed');

    // Closed: saving asks nothing.
    panel.dispose();
    await Promise.all(onDidSaveTextDocument.fire({ languageId: 'lightrocks-skill' }));
    equal(client().requests.length, 0, 'no request for a closed panel');
  });

  await test('Show net diagram: null, no model editor, no SVG, an unsupported request', async () => {
    world.respond = () => null;
    await vscode.commands.registered.get('lightrocks.showNetDiagram')();
    ok(/no skill, task or process at the cursor/.test(world.information.pop() || ''), 'an information message for null');
    equal(world.panels.length, 1, 'no new panel');

    world.activeTextEditor = editorOn('/ws/notes.txt', 'plaintext', 0, 0);
    const before = client().requests.length;
    await vscode.commands.registered.get('lightrocks.showNetDiagram')();
    equal(client().requests.length, before, 'nothing asked outside a model');
    ok(/open a LightRocks model/.test(world.information.pop() || ''), 'a message outside a model');

    world.activeTextEditor = editorOn('/ws/a.process', 'lightrocks-process', 0, 0);
    world.respond = () => ({ model: 'a.A', kind: 'process', svg: '<html><body>no</body></html>' });
    await vscode.commands.registered.get('lightrocks.showNetDiagram')();
    ok(/not an SVG/.test(world.errors.pop() || ''), 'an error for a non-SVG answer');

    world.respond = () => {
      throw Object.assign(new Error('Unhandled method lightrocks/netDiagram'), { code: -32601 });
    };
    await vscode.commands.registered.get('lightrocks.showNetDiagram')();
    ok(/does not support/.test(world.errors.pop() || ''), 'an error for MethodNotFound');
    client().requests.length = 0;
  });

  await test('Verify this process: workspace/executeCommand lightrocks.verify, findings in the output channel', async () => {
    world.activeTextEditor = editorOn('/ws/models/assembly/screwing/ScrewAssembly.process', 'lightrocks-process', 3, 0);
    world.respond = (method) => method === 'workspace/executeCommand'
      ? {
          summary: '2 findings: 1 error, 1 warning',
          findings: [
            { code: 'LR603', severity: 1, message: 'motion of `approach` collides', uri: 'file:///ws/models/assembly/screwing/ScrewAssembly.process', range: { start: { line: 14, character: 83 }, end: { line: 14, character: 90 } } },
            { code: 'LR611', severity: 'warning', message: 'no home pose', uri: 'file:///ws/models/cells/ScrewCell.workcell', range: { start: { line: 0, character: 0 }, end: { line: 0, character: 1 } } },
          ],
        }
      : null;
    await vscode.commands.registered.get('lightrocks.verifyProcess')();
    equal(client().requests.pop(), {
      method: 'workspace/executeCommand',
      params: { command: 'lightrocks.verify', arguments: ['file:///ws/models/assembly/screwing/ScrewAssembly.process'] },
    }, 'the request');
    const lines = channel().lines;
    equal(lines, [
      'Verifying models/assembly/screwing/ScrewAssembly.process …',
      'models/assembly/screwing/ScrewAssembly.process:15:84: error[LR603]: motion of `approach` collides',
      'models/cells/ScrewCell.workcell:1:1: warning[LR611]: no home pose',
      '2 findings: 1 error, 1 warning',
    ], 'the output channel');
    ok(channel().shown > 0, 'the output channel is shown');
  });

  await test('Step through the simulation: the steps in a quick pick, each revealing its place', async () => {
    world.activeTextEditor = editorOn('/ws/s.skill', 'lightrocks-skill', 5, 2);
    const place = { uri: 'file:///ws/s.skill', range: { start: { line: 12, character: 2 }, end: { line: 12, character: 30 } } };
    world.respond = (method) => method === 'lightrocks/simulationTrace'
      ? {
          model: 'a.S',
          steps: [
            { index: 0, time: 0, kind: 'release', label: 'S/open:opened', call: 'gripper.open', note: '', location: place },
            { index: 1, time: 1.23456, kind: 'compliant', label: 'S/spin:tightened', call: 'arm.spin', note: 'stopped by the joint limits', location: null },
          ],
        }
      : null;
    await vscode.commands.registered.get('lightrocks.showTrace')();
    equal(client().requests.pop(), {
      method: 'lightrocks/simulationTrace',
      params: { textDocument: { uri: 'file:///ws/s.skill' }, position: { line: 5, character: 2 } },
    }, 'the request');
    const pick = world.quickPicks.pop();
    ok(pick && pick.shown, 'a quick pick is shown');
    equal(pick.items.map((item) => [item.label, item.description, item.detail]), [
      ['0: S/open:opened', 'release gripper.open', 't = 0 s · s.skill:13'],
      ['1: S/spin:tightened', 'compliant arm.spin', 't = 1.235 s · no place in the models · stopped by the joint limits'],
    ], 'the items');
    pick.onDidChangeActive.fire([pick.items[0]]);
    await tick();
    equal(world.shownDocuments.pop(), { uri: 'file:///ws/s.skill', options: { selection: { converted: place.range }, preserveFocus: true, preview: true } }, 'the highlighted step is previewed');
    pick.selectedItems = [pick.items[0]];
    pick.onDidAccept.fire();
    await tick();
    ok(pick.hidden, 'accepting hides the pick');
    equal(world.shownDocuments.pop(), { uri: 'file:///ws/s.skill', options: { selection: { converted: place.range }, preserveFocus: false, preview: true } }, 'the accepted step is revealed with the focus');

    world.respond = () => null;
    await vscode.commands.registered.get('lightrocks.showTrace')();
    ok(/no skill, task or process at the cursor/.test(world.information.pop() || ''), 'an information message for null');
  });

  await test('render: paths, severities, findings, SVG', () => {
    const env = { workspaceFolder: '/ws', home: '/home/me' };
    equal(render.serverCommand('', env), 'lightrocks', 'empty path: lightrocks');
    equal(render.serverCommand('lightrocks', env), 'lightrocks', 'a bare name is looked up on PATH');
    equal(render.serverCommand('~/bin/lightrocks', env), '/home/me/bin/lightrocks', '~');
    equal(render.serverCommand('${workspaceFolder}/build/cli/lightrocks', env), '/ws/build/cli/lightrocks', '${workspaceFolder}');
    equal(render.serverCommand('/opt/lr/bin/lightrocks', env), '/opt/lr/bin/lightrocks', 'absolute');
    equal(render.workcellPath('', env), '', 'no workcell');
    equal(render.workcellPath('cells/A.workcell', {}), 'cells/A.workcell', 'relative without a folder stays');
    equal([1, 2, 3, 4, 'Error', undefined].map(render.severityName), ['error', 'warning', 'note', 'note', 'error', 'error'], 'severities');
    equal(render.formatFinding({ severity: 2, message: 'm' }, String), 'warning: m', 'a finding without a place or code');
    equal(render.verifyReport(null, String), ['The server sent no verification result.'], 'no result');
    equal(render.verifyReport({ findings: [] }, String), ['0 findings'], 'no summary');
    equal(render.sanitizeSvg('<!-- x --><svg/>'), '<svg/>', 'an empty SVG');
    equal(render.sanitizeSvg('<svgx></svgx>'), undefined, 'another element');
    equal(render.sanitizeSvg('<!-- x -->\n<svg viewBox="0 0 1 1"></svg>'), '<svg viewBox="0 0 1 1"></svg>', 'a leading comment');
    equal(render.sanitizeSvg('text <svg></svg>'), undefined, 'text before the SVG');
    equal(render.sanitizeSvg(42), undefined, 'not a string');
    equal(render.escapeHtml('<a href="x">&\'</a>'), '&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;', 'escaping');
    ok(!render.diagramHtml({ model: '<b>', svg: '<svg></svg>', cspSource: 'c' }).includes('<b>'), 'the model name is escaped');
  });

  await test('deactivate stops the client', async () => {
    const last = client();
    await extension.deactivate();
    ok(last.stopped, 'stopped');
  });

  for (const line of results) console.log(line);
  console.log(`client: ${results.length + failures.length} tests, ${checks} checks`);
  if (failures.length > 0) {
    for (const failure of failures) console.log(`FAIL: ${failure}`);
    console.log(`client: FAILED (${failures.length} failures)`);
    process.exit(1);
  }
  console.log('client: OK');
}

main().catch((error) => {
  console.log(`FAIL: ${error && error.stack ? error.stack : error}`);
  process.exit(1);
});
