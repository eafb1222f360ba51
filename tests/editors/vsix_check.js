// Checks a packaged extension (.vsix, a zip file): it holds the manifest, the grammars, the
// language configuration, the client and vscode-languageclient with everything that needs;
// it holds no devDependency; and its client loads from the unpacked package alone.
//
//   node tests/editors/vsix_check.js FILE.vsix UNPACK_DIR
'use strict';

const fs = require('fs');
const path = require('path');
const zlib = require('zlib');
const Module = require('module');

const [vsixFile, unpackDir] = process.argv.slice(2);
if (!vsixFile || !unpackDir) {
  console.log('usage: node vsix_check.js FILE.vsix UNPACK_DIR');
  process.exit(2);
}
const root = path.resolve(__dirname, '..', '..');
const sourceManifest = JSON.parse(fs.readFileSync(path.join(root, 'editors', 'vscode', 'package.json'), 'utf8'));
const failures = [];
let checks = 0;
const check = (ok, text) => {
  checks += 1;
  if (!ok) failures.push(text);
  return ok;
};

/** The entries of a zip file: name -> () => Buffer. */
function readZip(buffer) {
  let end = -1;
  for (let at = buffer.length - 22; at >= Math.max(0, buffer.length - 22 - 0xffff); at -= 1) {
    if (buffer.readUInt32LE(at) === 0x06054b50) {
      end = at;
      break;
    }
  }
  if (end < 0) throw new Error('no end of central directory: not a zip file');
  const count = buffer.readUInt16LE(end + 10);
  let at = buffer.readUInt32LE(end + 16);
  const entries = new Map();
  for (let index = 0; index < count; index += 1) {
    if (buffer.readUInt32LE(at) !== 0x02014b50) throw new Error(`bad central directory entry ${index}`);
    const method = buffer.readUInt16LE(at + 10);
    const compressedSize = buffer.readUInt32LE(at + 20);
    const nameLength = buffer.readUInt16LE(at + 28);
    const extraLength = buffer.readUInt16LE(at + 30);
    const commentLength = buffer.readUInt16LE(at + 32);
    const localHeader = buffer.readUInt32LE(at + 42);
    const name = buffer.toString('utf8', at + 46, at + 46 + nameLength);
    entries.set(name, () => {
      if (buffer.readUInt32LE(localHeader) !== 0x04034b50) throw new Error(`bad local header of ${name}`);
      const start = localHeader + 30 + buffer.readUInt16LE(localHeader + 26) + buffer.readUInt16LE(localHeader + 28);
      const data = buffer.subarray(start, start + compressedSize);
      if (method === 0) return Buffer.from(data);
      if (method === 8) return zlib.inflateRawSync(data);
      throw new Error(`${name}: compression method ${method}`);
    });
    at += 46 + nameLength + extraLength + commentLength;
  }
  return entries;
}

let entries;
try {
  entries = readZip(fs.readFileSync(vsixFile));
} catch (error) {
  console.log(`FAIL: ${vsixFile}: ${error.message}`);
  process.exit(1);
}
const names = [...entries.keys()];
const has = (name) => entries.has(name);

// ---- what must be in it ----
const required = [
  'extension.vsixmanifest',
  'extension/package.json',
  'extension/language-configuration.json',
  `extension/${path.posix.normalize(sourceManifest.main)}`,
  'extension/client/render.js',
  'extension/node_modules/vscode-languageclient/package.json',
  'extension/node_modules/vscode-languageclient/node.js',
  'extension/node_modules/vscode-languageserver-protocol/package.json',
  'extension/node_modules/vscode-jsonrpc/package.json',
];
for (const grammar of sourceManifest.contributes.grammars) required.push(`extension/${path.posix.normalize(grammar.path)}`);
for (const name of required) check(has(name), `${name} is not in the vsix`);
check(names.some((name) => /^extension\/LICENSE(\.txt|\.md)?$/i.test(name)), 'no LICENSE in the vsix');
check(names.some((name) => /^extension\/readme\.md$/i.test(name)), 'no README in the vsix');

// ---- what must not ----
for (const name of names) {
  check(!/^extension\/node_modules\/(@vscode\/vsce|vscode-textmate|vscode-oniguruma|@types)\b/.test(name), `a devDependency is in the vsix: ${name}`);
  check(!/^extension\/(dist|scripts)\//.test(name) && !/\.vsix$/.test(name), `${name} should not be in the vsix`);
  check(!name.includes('..') && !name.startsWith('/'), `unsafe entry name ${name}`);
}
if (has('extension/package.json')) {
  const packaged = JSON.parse(entries.get('extension/package.json')().toString('utf8'));
  for (const field of ['name', 'publisher', 'version', 'main', 'engines', 'activationEvents', 'contributes', 'dependencies']) {
    check(JSON.stringify(packaged[field]) === JSON.stringify(sourceManifest[field]), `the packaged package.json has another ${field}`);
  }
}
check(
  /lightrocks-\d+\.\d+\.\d+\.vsix$/.test(path.basename(vsixFile)) && path.basename(vsixFile) === `lightrocks-${sourceManifest.version}.vsix`,
  `the package is named ${path.basename(vsixFile)}, not lightrocks-${sourceManifest.version}.vsix`,
);

// ---- unpacked, the production dependencies resolve inside it ----
fs.rmSync(unpackDir, { recursive: true, force: true });
for (const [name, read] of entries) {
  if (name.endsWith('/')) continue;
  const target = path.join(unpackDir, ...name.split('/'));
  fs.mkdirSync(path.dirname(target), { recursive: true });
  fs.writeFileSync(target, read());
}
const extensionDir = path.join(unpackDir, 'extension');
const inside = (file) => path.resolve(file).startsWith(path.resolve(extensionDir) + path.sep);
const seen = new Set();
const resolveClosure = (fromDir, dependencies, chain) => {
  for (const name of Object.keys(dependencies || {})) {
    // Node's lookup: node_modules/NAME in this folder and each folder above it. (Not
    // require.resolve of NAME/package.json: a package's `exports` may not export that.)
    let manifestFile;
    for (let dir = fromDir; ; dir = path.dirname(dir)) {
      const candidate = path.join(dir, 'node_modules', name, 'package.json');
      if (path.basename(dir) !== 'node_modules' && fs.existsSync(candidate)) {
        manifestFile = candidate;
        break;
      }
      if (path.dirname(dir) === dir) break;
    }
    if (!manifestFile) {
      check(false, `${[...chain, name].join(' -> ')}: not in the vsix`);
      continue;
    }
    check(inside(manifestFile), `${[...chain, name].join(' -> ')} resolves outside the unpacked vsix: ${manifestFile}`);
    if (seen.has(manifestFile)) continue;
    seen.add(manifestFile);
    const dependency = JSON.parse(fs.readFileSync(manifestFile, 'utf8'));
    resolveClosure(path.dirname(manifestFile), dependency.dependencies, [...chain, name]);
  }
};
resolveClosure(extensionDir, sourceManifest.dependencies, ['lightrocks']);
check(seen.size >= 4, `only ${seen.size} production packages found in the vsix`);

// ---- the packaged client loads, with vscode-languageclient from the vsix ----
// `vscode` exists only inside VS Code: a stand-in whose every member is a constructor (the
// language client extends some of VS Code's classes when it loads).
const members = new WeakMap();
const standIn = (name) => {
  const target = function vscodeStandIn() {};
  members.set(target, {});
  return new Proxy(target, {
    get(self, key) {
      if (key === 'prototype') return self.prototype;
      if (typeof key === 'symbol') return undefined;
      const own = members.get(self);
      if (!(key in own)) own[key] = standIn(`${name}.${key}`);
      return own[key];
    },
    construct: () => ({}),
    apply: () => undefined,
  });
};
const vscode = standIn('vscode');
const load = Module._load;
Module._load = function (request, ...rest) {
  if (request === 'vscode') return vscode;
  return load.call(this, request, ...rest);
};
let clientModule;
try {
  clientModule = require(path.join(extensionDir, sourceManifest.main));
} catch (error) {
  check(false, `the packaged client does not load: ${error && error.stack ? error.stack : error}`);
}
if (clientModule) {
  check(typeof clientModule.activate === 'function' && typeof clientModule.deactivate === 'function', 'the packaged client exports no activate and deactivate');
  const languageClient = Object.keys(require.cache).find((file) => /[\\/]vscode-languageclient[\\/]lib[\\/]node[\\/]main\.js$/.test(file));
  check(languageClient && inside(languageClient), `vscode-languageclient was not loaded from the vsix (${languageClient})`);
}
Module._load = load;

console.log(`vsix: ${path.basename(vsixFile)}, ${names.length} entries, ${seen.size} production packages, ${checks} checks`);
if (failures.length > 0) {
  for (const failure of failures) console.log(`FAIL: ${failure}`);
  console.log(`vsix: FAILED (${failures.length} failures)`);
  process.exit(1);
}
console.log('vsix: OK');
