// The answers of the real server to the requests the VS Code client's commands send, checked
// against what the client reads from them (editors/vscode/client/render.js): `lightrocks lsp`
// is started over stdio with vscode-jsonrpc, the protocol library of vscode-languageclient, on
// a copy of the shipped models, and asked
//
//   lightrocks/netDiagram        on a process, a skill and an action (null);
//   lightrocks/simulationTrace   on the process, with the workcell of initializationOptions;
//   workspace/executeCommand     lightrocks.verify on the process.
//
//   LIGHTROCKS=build/cli/lightrocks LR_NODE_MODULES=editors/vscode/node_modules \
//     node tests/editors/client_contract_test.js WORK_DIR
//
// WORK_DIR receives the copy of models/ and lightrocks.toml (client_contract_test.sh makes one).
'use strict';

const cp = require('child_process');
const fs = require('fs');
const path = require('path');
const { createRequire } = require('module');

const root = path.resolve(__dirname, '..', '..');
const render = require(path.join(root, 'editors', 'vscode', 'client', 'render.js'));
const requireDeps = createRequire(
  process.env.LR_NODE_MODULES
    ? path.join(path.resolve(process.env.LR_NODE_MODULES), '..', 'resolve-from-here.js')
    : path.join(root, 'editors', 'vscode', 'package.json'),
);
// vscode-jsonrpc as vscode-languageclient finds it: the version the extension ships.
const languageClientDir = path.dirname(requireDeps.resolve('vscode-languageclient/package.json'));
const rpc = createRequire(path.join(languageClientDir, 'package.json'))('vscode-jsonrpc/node');

const server = process.env.LIGHTROCKS;
const work = process.argv[2];
const timeoutMs = Number(process.env.LR_TIMEOUT_MS || 120000);
const failures = [];
let checks = 0;
const check = (ok, text) => {
  checks += 1;
  if (!ok) failures.push(text);
  return ok;
};
const uriOf = (file) => `file://${file.split(path.sep).map(encodeURIComponent).join('/')}`;
const within = (promise, what, ms = timeoutMs) =>
  Promise.race([promise, new Promise((_, reject) => setTimeout(() => reject(new Error(`${what}: no answer within ${ms} ms`)), ms))]);

async function main() {
  if (!server || !work) throw new Error('usage: LIGHTROCKS=... node client_contract_test.js WORK_DIR');
  const models = path.join(work, 'models');
  const processFile = path.join(models, 'assembly', 'screwing', 'ScrewAssembly.process');
  const skillFile = path.join(models, 'assembly', 'screwing', 'Screwing.skill');
  const actionFile = path.join(models, 'assembly', 'screwing', 'Spin.action');
  const workcell = path.join(models, 'cells', 'ScrewCell.workcell');

  const child = cp.spawn(server, ['lsp'], { cwd: work, stdio: ['pipe', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (data) => { stderr += data.toString(); });
  let exited;
  child.on('exit', (code, signal) => { exited = { code, signal }; });
  const connection = rpc.createMessageConnection(new rpc.StreamMessageReader(child.stdout), new rpc.StreamMessageWriter(child.stdin));
  const published = new Map();
  connection.onNotification('textDocument/publishDiagnostics', (params) => published.set(params.uri, params.diagnostics));
  connection.onRequest(() => null); // workspace/configuration, client/registerCapability, ...
  connection.listen();
  try {
    const init = await within(connection.sendRequest('initialize', {
      processId: process.pid,
      rootUri: uriOf(work),
      workspaceFolders: [{ uri: uriOf(work), name: 'models' }],
      capabilities: { general: { positionEncodings: ['utf-16'] }, workspace: { configuration: false } },
      initializationOptions: { workcell },
    }), 'initialize');
    const capabilities = (init && init.capabilities) || {};
    const commands = (capabilities.executeCommandProvider && capabilities.executeCommandProvider.commands) || [];
    check(commands.includes('lightrocks.verify'), `executeCommandProvider does not list lightrocks.verify: ${JSON.stringify(commands)}`);
    connection.sendNotification('initialized', {});
    const open = (file, languageId) => {
      const uri = uriOf(file);
      connection.sendNotification('textDocument/didOpen', { textDocument: { uri, languageId, version: 1, text: fs.readFileSync(file, 'utf8') } });
      return uri;
    };
    const processUri = open(processFile, 'lightrocks-process');
    const skillUri = open(skillFile, 'lightrocks-skill');
    const actionUri = open(actionFile, 'lightrocks-action');
    const at = (uri, line, character) => ({ textDocument: { uri }, position: { line, character } });
    // The server answers from its last check of the models: until the first check of the
    // open models is done, lightrocks/netDiagram is null. Ask until it is not.
    const start = Date.now();
    for (;;) {
      if (exited) throw new Error(`the server exited (${JSON.stringify(exited)})`);
      const first = await within(connection.sendRequest('lightrocks/netDiagram', at(skillUri, 6, 2)), 'lightrocks/netDiagram');
      if (first) break;
      if (Date.now() - start > timeoutMs) throw new Error(`lightrocks/netDiagram on Screwing.skill is still null after ${timeoutMs} ms`);
      await new Promise((resolve) => setTimeout(resolve, 100));
    }
    console.log(`the first net diagram after ${Date.now() - start} ms; diagnostics published for ${published.size} files`);

    // ---- net diagrams ----
    for (const [uri, model, kind] of [
      [processUri, 'assembly.screwing.ScrewAssembly', 'process'],
      [skillUri, 'assembly.screwing.Screwing', 'skill'],
    ]) {
      const diagram = await within(connection.sendRequest('lightrocks/netDiagram', at(uri, 6, 2)), 'lightrocks/netDiagram');
      if (!check(diagram && typeof diagram === 'object', `lightrocks/netDiagram on ${model}: ${JSON.stringify(diagram)}`)) continue;
      check(diagram.model === model, `lightrocks/netDiagram: model ${diagram.model}, not ${model}`);
      check(diagram.kind === kind, `lightrocks/netDiagram: kind ${diagram.kind}, not ${kind}`);
      const svg = render.sanitizeSvg(diagram.svg);
      check(svg !== undefined, `lightrocks/netDiagram on ${model}: the client takes the answer for no SVG: ${String(diagram.svg).slice(0, 200)}`);
      const html = svg ? render.diagramHtml({ model: diagram.model, kind: diagram.kind, svg, cspSource: 'vscode-webview:' }) : '';
      check(!/<script/i.test(html), `the page of ${model} would hold a script`);
      console.log(`lightrocks/netDiagram ${model}: ${kind}, SVG of ${String(diagram.svg).length} characters`);
    }
    const none = await within(connection.sendRequest('lightrocks/netDiagram', at(actionUri, 4, 2)), 'lightrocks/netDiagram');
    check(none === null, `lightrocks/netDiagram on an action should be null, is ${JSON.stringify(none).slice(0, 200)}`);

    // ---- the simulation trace ----
    const trace = await within(connection.sendRequest('lightrocks/simulationTrace', at(processUri, 6, 2)), 'lightrocks/simulationTrace');
    if (check(trace && typeof trace === 'object' && Array.isArray(trace.steps), `lightrocks/simulationTrace: ${JSON.stringify(trace).slice(0, 300)}`)) {
      check(typeof trace.model === 'string' && trace.model !== '', `lightrocks/simulationTrace: model ${trace.model}`);
      check(trace.steps.length > 0, 'lightrocks/simulationTrace: no steps');
      let located = 0;
      trace.steps.forEach((step, position) => {
        const where = `lightrocks/simulationTrace step ${position}`;
        check(Number.isInteger(step.index), `${where}: index ${step.index}`);
        check(typeof step.time === 'number' && Number.isFinite(step.time), `${where}: time ${step.time}`);
        check(typeof step.kind === 'string' && typeof step.label === 'string' && step.label !== '', `${where}: kind ${step.kind}, label ${step.label}`);
        if (step.location !== null) {
          located += 1;
          const range = step.location && step.location.range;
          check(
            typeof step.location.uri === 'string' && step.location.uri.startsWith('file://') && range && range.start && range.end &&
              Number.isInteger(range.start.line) && Number.isInteger(range.start.character),
            `${where}: location ${JSON.stringify(step.location)}`,
          );
        }
      });
      const items = render.traceItems(trace.steps, (uri) => path.relative(work, decodeURIComponent(uri.replace(/^file:\/\//, ''))));
      check(items.length === trace.steps.length, 'the quick pick has another number of items than steps');
      console.log(`lightrocks/simulationTrace ${trace.model}: ${trace.steps.length} steps, ${located} with a place in the models`);
      for (const item of items.slice(0, 3)) console.log(`  ${item.label} | ${item.description} | ${item.detail}`);
    }

    // ---- verify ----
    const verified = await within(
      connection.sendRequest('workspace/executeCommand', { command: 'lightrocks.verify', arguments: [processUri] }),
      'workspace/executeCommand lightrocks.verify',
    );
    if (check(verified && typeof verified === 'object', `lightrocks.verify: ${JSON.stringify(verified).slice(0, 300)}`)) {
      check(typeof verified.summary === 'string' && verified.summary !== '', `lightrocks.verify: summary ${verified.summary}`);
      check(Array.isArray(verified.findings), 'lightrocks.verify: findings is no array');
      for (const finding of verified.findings || []) {
        check(typeof finding.code === 'string' && /^LR\d{3}$/.test(finding.code), `lightrocks.verify: finding code ${finding.code}`);
        check(typeof finding.message === 'string' && finding.message !== '', 'lightrocks.verify: a finding without a message');
        check(['error', 'warning', 'note'].includes(render.severityName(finding.severity)), `lightrocks.verify: severity ${finding.severity}`);
      }
      const lines = render.verifyReport(verified, (uri) => path.relative(work, decodeURIComponent(uri.replace(/^file:\/\//, ''))));
      console.log('lightrocks.verify, as the output channel shows it:');
      for (const line of lines) console.log(`  ${line}`);
    }

    await within(connection.sendRequest('shutdown'), 'shutdown', 10000);
    connection.sendNotification('exit');
  } finally {
    setTimeout(() => { if (!exited) child.kill('SIGKILL'); }, 3000).unref();
    if (failures.length > 0 && stderr) console.log(`the server's stderr:\n${stderr.slice(-3000)}`);
  }
}

main()
  .catch((error) => failures.push(error && error.stack ? error.stack : String(error)))
  .then(() => {
    console.log(`client contract: ${checks} checks`);
    if (failures.length > 0) {
      for (const failure of failures) console.log(`FAIL: ${failure}`);
      console.log(`client contract: FAILED (${failures.length} failures)`);
      process.exit(1);
    }
    console.log('client contract: OK');
    process.exit(0);
  });
