// @ts-check
// The LightRocks extension: starts `lightrocks lsp` (LSP 3.17 over stdio) for the six model
// languages and adds the commands that use the server's custom requests (docs/editors.md).
'use strict';

const os = require('os');
const vscode = require('vscode');
const { LanguageClient, ExecuteCommandRequest, DidChangeConfigurationNotification } = require('vscode-languageclient/node');
const render = require('./render');

const LANGUAGES = [
  'lightrocks-cd',
  'lightrocks-action',
  'lightrocks-skill',
  'lightrocks-task',
  'lightrocks-process',
  'lightrocks-workcell',
];
const MODEL_FILES = '**/{*.cd,*.action,*.skill,*.task,*.process,*.workcell,lightrocks.toml}';
const NET_DIAGRAM_REQUEST = 'lightrocks/netDiagram';
const SIMULATION_TRACE_REQUEST = 'lightrocks/simulationTrace';
const VERIFY_COMMAND = 'lightrocks.verify';
const METHOD_NOT_FOUND = -32601;
const REQUEST_CANCELLED = -32800;

/** @type {LanguageClient | undefined} */
let client;
/** @type {Promise<void> | undefined} */
let starting;
/** @type {vscode.FileSystemWatcher | undefined} */
let watcher;
/** @type {vscode.OutputChannel} */
let results;
/** @type {vscode.OutputChannel} */
let serverLog;

/**
 * The open net diagram panels, by model name.
 * @type {Map<string, { panel: vscode.WebviewPanel, params: any, generation: number }>}
 */
const diagrams = new Map();

/** @param {vscode.ExtensionContext} context */
function activate(context) {
  results = vscode.window.createOutputChannel('LightRocks');
  serverLog = vscode.window.createOutputChannel('LightRocks Language Server');
  context.subscriptions.push(
    results,
    serverLog,
    vscode.commands.registerCommand('lightrocks.showNetDiagram', showNetDiagram),
    vscode.commands.registerCommand('lightrocks.verifyProcess', verifyProcess),
    vscode.commands.registerCommand('lightrocks.showTrace', showTrace),
    vscode.commands.registerCommand('lightrocks.restartServer', restartServer),
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (event.affectsConfiguration('lightrocks.path')) return restartServer();
      if (event.affectsConfiguration('lightrocks.workcell')) return changeWorkcell();
      return undefined;
    }),
    vscode.workspace.onDidSaveTextDocument((document) => {
      if (LANGUAGES.includes(document.languageId)) refreshDiagrams();
    }),
    { dispose: () => { for (const { panel } of diagrams.values()) panel.dispose(); } },
  );
  starting = startServer();
  return starting;
}

function deactivate() {
  return stopServer();
}

function environment() {
  const folders = vscode.workspace.workspaceFolders;
  return {
    workspaceFolder: folders && folders.length > 0 ? folders[0].uri.fsPath : undefined,
    home: os.homedir(),
  };
}

/** The workcell of the setting `lightrocks.workcell`, as the server is to get it. */
function configuredWorkcell() {
  return render.workcellPath(vscode.workspace.getConfiguration('lightrocks').get('workcell'), environment());
}

async function startServer() {
  const command = render.serverCommand(vscode.workspace.getConfiguration('lightrocks').get('path'), environment());
  watcher = vscode.workspace.createFileSystemWatcher(MODEL_FILES);
  // No `transport`: the client then talks over the server's stdin and stdout and adds no
  // `--stdio` argument, so the server is started exactly as `<lightrocks.path> lsp`.
  /** @type {import('vscode-languageclient/node').Executable} */
  const serverOptions = { command, args: ['lsp'] };
  /** @type {import('vscode-languageclient/node').LanguageClientOptions} */
  const clientOptions = {
    documentSelector: LANGUAGES.flatMap((language) => [
      { scheme: 'file', language },
      { scheme: 'untitled', language },
    ]),
    // A function: read again whenever the client (re)starts the server.
    initializationOptions: () => ({ workcell: configuredWorkcell() }),
    outputChannel: serverLog,
    synchronize: { fileEvents: watcher },
  };
  client = new LanguageClient('lightrocks', 'LightRocks Language Server', serverOptions, clientOptions);
  try {
    await client.start();
  } catch (error) {
    serverLog.appendLine(`Could not start \`${command} lsp\`: ${message(error)}`);
    const settings = 'Open Settings';
    vscode.window
      .showErrorMessage(
        `LightRocks: could not start the language server \`${command} lsp\` (${message(error)}). Set "lightrocks.path" to the lightrocks executable.`,
        settings,
      )
      .then((choice) => {
        if (choice === settings) vscode.commands.executeCommand('workbench.action.openSettings', 'lightrocks.path');
      });
  }
}

async function stopServer() {
  const stopping = client;
  client = undefined;
  if (watcher) watcher.dispose();
  watcher = undefined;
  if (stopping) {
    try {
      await stopping.stop();
    } catch (error) {
      serverLog.appendLine(`Stopping the language server: ${message(error)}`);
    }
  }
}

/**
 * A changed `lightrocks.workcell`: the running server is told with
 * `workspace/didChangeConfiguration` `{ settings: { lightrocks: { workcell } } }`; a server
 * that does not run is started anew.
 */
async function changeWorkcell() {
  if (starting) await starting.catch(() => undefined);
  if (!client || !client.isRunning()) return restartServer();
  try {
    await client.sendNotification(DidChangeConfigurationNotification.type, {
      settings: { lightrocks: { workcell: configuredWorkcell() } },
    });
  } catch (error) {
    serverLog.appendLine(`Telling the server the new workcell: ${message(error)}`);
    return restartServer();
  }
  return undefined;
}

async function restartServer() {
  if (starting) await starting.catch(() => undefined);
  starting = stopServer().then(startServer);
  return starting;
}

/** The client, once it runs; else a message and undefined. */
async function runningClient() {
  if (starting) await starting.catch(() => undefined);
  if (client && client.isRunning()) return client;
  vscode.window.showErrorMessage(
    'LightRocks: the language server is not running (see the output channel "LightRocks Language Server", or run "LightRocks: Restart the language server").',
  );
  return undefined;
}

/** The active editor when it shows a LightRocks model; else a message and undefined. */
function modelEditor() {
  const editor = vscode.window.activeTextEditor;
  if (editor && LANGUAGES.includes(editor.document.languageId)) return editor;
  vscode.window.showInformationMessage('LightRocks: open a LightRocks model (.skill, .task, .process, …) first.');
  return undefined;
}

/** @param {unknown} error */
function message(error) {
  return error instanceof Error ? error.message : String(error);
}

/**
 * Sends a request; shows an error and returns undefined when it fails.
 * @param {LanguageClient} languageClient
 * @param {string} title what the progress indicator says
 * @param {(token: vscode.CancellationToken) => Promise<any>} send
 * @param {boolean} [notify] a cancellable notification instead of the status bar
 */
async function request(languageClient, title, send, notify) {
  try {
    const result = await vscode.window.withProgress(
      { location: notify ? vscode.ProgressLocation.Notification : vscode.ProgressLocation.Window, title, cancellable: !!notify },
      (_progress, token) => send(token),
    );
    return { result };
  } catch (error) {
    const code = error && typeof error === 'object' && 'code' in error ? /** @type {any} */ (error).code : undefined;
    if (code === REQUEST_CANCELLED) return undefined;
    if (code === METHOD_NOT_FOUND) {
      vscode.window.showErrorMessage(`LightRocks: this lightrocks server does not support "${title}" (a newer lightrocks has it).`);
    } else {
      vscode.window.showErrorMessage(`LightRocks: ${title} failed: ${message(error)}`);
    }
    return undefined;
  }
}

/**
 * The parameters `{ textDocument: { uri }, position }` of the custom requests, at the cursor.
 * @param {LanguageClient} languageClient
 * @param {vscode.TextEditor} editor
 */
function cursorParams(languageClient, editor) {
  const position = editor.selection.active;
  return {
    textDocument: { uri: languageClient.code2ProtocolConverter.asUri(editor.document.uri) },
    position: { line: position.line, character: position.character },
  };
}

// ---- LightRocks: Show net diagram ----

async function showNetDiagram() {
  const languageClient = await runningClient();
  if (!languageClient) return;
  const editor = modelEditor();
  if (!editor) return;
  const params = cursorParams(languageClient, editor);
  const answer = await request(languageClient, 'net diagram', (token) =>
    languageClient.sendRequest(NET_DIAGRAM_REQUEST, params, token),
  );
  if (!answer) return;
  const diagram = answer.result;
  if (!diagram) {
    vscode.window.showInformationMessage('LightRocks: there is no skill, task or process at the cursor.');
    return;
  }
  const svg = render.sanitizeSvg(diagram.svg);
  if (!svg || typeof diagram.model !== 'string') {
    vscode.window.showErrorMessage('LightRocks: the server sent a net diagram that is not an SVG.');
    return;
  }
  let entry = diagrams.get(diagram.model);
  if (entry) {
    entry.params = params;
    entry.panel.reveal(undefined, true);
  } else {
    const panel = vscode.window.createWebviewPanel(
      'lightrocks.netDiagram',
      diagram.model,
      { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
      { enableScripts: false, enableCommandUris: false, enableFindWidget: true, localResourceRoots: [] },
    );
    entry = { panel, params, generation: 0 };
    const opened = entry;
    panel.onDidDispose(() => {
      for (const [name, value] of diagrams) if (value === opened) diagrams.delete(name);
    });
    diagrams.set(diagram.model, entry);
  }
  entry.generation += 1;
  entry.panel.webview.html = render.diagramHtml({
    model: diagram.model,
    kind: diagram.kind,
    svg,
    cspSource: entry.panel.webview.cspSource,
  });
}

/** Asks again for every open diagram, after a model was saved. */
async function refreshDiagrams() {
  if (diagrams.size === 0 || !client || !client.isRunning()) return;
  const languageClient = client;
  await Promise.all(
    [...diagrams.entries()].map(async ([name, entry]) => {
      const generation = ++entry.generation;
      let diagram;
      let failure;
      try {
        diagram = await languageClient.sendRequest(NET_DIAGRAM_REQUEST, entry.params);
      } catch (error) {
        failure = message(error);
      }
      if (generation !== entry.generation || diagrams.get(name) !== entry) return; // a newer answer is coming
      const webview = entry.panel.webview;
      const svg = diagram ? render.sanitizeSvg(diagram.svg) : undefined;
      if (failure || !diagram || !svg) {
        const why = failure
          ? `The net diagram could not be made again: ${failure}`
          : 'After the last save there is no skill, task or process at the place this diagram was opened from. Run "LightRocks: Show net diagram" again.';
        webview.html = render.messageHtml({ title: name, message: why, cspSource: webview.cspSource });
        return;
      }
      if (diagram.model !== name) {
        diagrams.delete(name);
        diagrams.set(diagram.model, entry);
        entry.panel.title = diagram.model;
      }
      webview.html = render.diagramHtml({ model: diagram.model, kind: diagram.kind, svg, cspSource: webview.cspSource });
    }),
  );
}

// ---- LightRocks: Verify this process ----

async function verifyProcess() {
  const languageClient = await runningClient();
  if (!languageClient) return;
  const editor = modelEditor();
  if (!editor) return;
  const uri = languageClient.code2ProtocolConverter.asUri(editor.document.uri);
  const label = (/** @type {string} */ findingUri) =>
    vscode.workspace.asRelativePath(languageClient.protocol2CodeConverter.asUri(findingUri), false);
  results.clear();
  results.appendLine(`Verifying ${label(uri)} …`);
  results.show(true);
  const answer = await request(
    languageClient,
    'verification',
    (token) => languageClient.sendRequest(ExecuteCommandRequest.type, { command: VERIFY_COMMAND, arguments: [uri] }, token),
    true,
  );
  if (!answer) {
    results.appendLine('Verification did not finish.');
    return;
  }
  for (const line of render.verifyReport(answer.result, label)) results.appendLine(line);
  results.show(true);
}

// ---- LightRocks: Step through the simulation ----

async function showTrace() {
  const languageClient = await runningClient();
  if (!languageClient) return;
  const editor = modelEditor();
  if (!editor) return;
  const params = cursorParams(languageClient, editor);
  const answer = await request(languageClient, 'simulation trace', (token) =>
    languageClient.sendRequest(SIMULATION_TRACE_REQUEST, params, token),
  );
  if (!answer) return;
  const trace = answer.result;
  if (!trace) {
    vscode.window.showInformationMessage('LightRocks: there is no skill, task or process at the cursor to simulate.');
    return;
  }
  const label = (/** @type {string} */ uri) =>
    vscode.workspace.asRelativePath(languageClient.protocol2CodeConverter.asUri(uri), false);
  const items = render.traceItems(trace.steps, label);
  if (items.length === 0) {
    vscode.window.showInformationMessage(`LightRocks: the simulation of ${trace.model} has no steps.`);
    return;
  }
  const pick = vscode.window.createQuickPick();
  pick.title = `Simulation of ${trace.model}`;
  pick.placeholder = 'Step through the simulation: the highlighted step is shown in the editor; Enter goes there';
  pick.matchOnDescription = true;
  pick.matchOnDetail = true;
  pick.items = items;
  pick.onDidChangeActive((active) => {
    const item = /** @type {any} */ (active[0]);
    if (item && item.step && item.step.location) reveal(languageClient, item.step.location, true);
  });
  pick.onDidAccept(() => {
    const item = /** @type {any} */ (pick.selectedItems[0] || pick.activeItems[0]);
    pick.hide();
    if (!item) return;
    if (item.step && item.step.location) reveal(languageClient, item.step.location, false);
    else vscode.window.showInformationMessage(`LightRocks: step ${item.label} has no place in the models.`);
  });
  pick.onDidHide(() => pick.dispose());
  pick.show();
}

/**
 * Opens the location of a step and selects its range.
 * @param {LanguageClient} languageClient
 * @param {{ uri: string, range: any }} location
 * @param {boolean} preview keep the focus in the quick pick
 */
async function reveal(languageClient, location, preview) {
  try {
    const uri = languageClient.protocol2CodeConverter.asUri(location.uri);
    const range = languageClient.protocol2CodeConverter.asRange(location.range);
    const document = await vscode.workspace.openTextDocument(uri);
    const shown = await vscode.window.showTextDocument(document, { selection: range, preserveFocus: preview, preview: true });
    if (range) shown.revealRange(range, vscode.TextEditorRevealType.InCenterIfOutsideViewport);
  } catch (error) {
    vscode.window.showErrorMessage(`LightRocks: cannot open ${location.uri}: ${message(error)}`);
  }
}

module.exports = { activate, deactivate };
