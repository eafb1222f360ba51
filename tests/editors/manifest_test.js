// The manifest of the VS Code extension (editors/vscode/package.json) and the files it names,
// checked with plain Node: what `vsce package` requires, that every contributed file exists
// and parses, that every contributed command is registered by the client under its id, that
// the activation events are well formed, and that the lock file agrees with the manifest (so
// that `npm ci` works).
//
//   node tests/editors/manifest_test.js
'use strict';

const fs = require('fs');
const path = require('path');
const { builtinModules } = require('module');

const root = path.resolve(__dirname, '..', '..');
const extensionDir = path.join(root, 'editors', 'vscode');
const failures = [];
let checks = 0;
const check = (ok, text) => {
  checks += 1;
  if (!ok) failures.push(text);
  return ok;
};

const LANGUAGES = {
  'lightrocks-cd': '.cd',
  'lightrocks-action': '.action',
  'lightrocks-skill': '.skill',
  'lightrocks-task': '.task',
  'lightrocks-process': '.process',
  'lightrocks-workcell': '.workcell',
};
const COMMANDS = ['lightrocks.showNetDiagram', 'lightrocks.verifyProcess', 'lightrocks.showTrace'];
const SEMVER = /^(0|[1-9]\d*)\.(0|[1-9]\d*)\.(0|[1-9]\d*)(?:-[0-9A-Za-z.-]+)?(?:\+[0-9A-Za-z.-]+)?$/;

const inExtension = (relative) => path.join(extensionDir, relative);
const readJson = (file, what) => {
  try {
    return JSON.parse(fs.readFileSync(file, 'utf8'));
  } catch (error) {
    check(false, `${what}: ${path.relative(root, file)} is not JSON: ${error.message}`);
    return undefined;
  }
};
const exists = (relative) => typeof relative === 'string' && fs.existsSync(inExtension(relative));
const compiles = (source, what) => {
  try {
    new RegExp(source);
    return check(true, '');
  } catch (error) {
    return check(false, `${what}: the regular expression ${JSON.stringify(source)} does not compile: ${error.message}`);
  }
};

const manifest = readJson(inExtension('package.json'), 'manifest');
if (!manifest) finish();

// ---- what vsce requires ----
check(typeof manifest.name === 'string' && /^[a-z0-9][a-z0-9-]*$/.test(manifest.name), `name ${JSON.stringify(manifest.name)}: lower case letters, digits and -`);
check(manifest.publisher === 'lightrocks', `publisher is ${JSON.stringify(manifest.publisher)}, not "lightrocks"`);
check(typeof manifest.version === 'string' && SEMVER.test(manifest.version), `version ${JSON.stringify(manifest.version)} is no semantic version`);
check(typeof manifest.displayName === 'string' && manifest.displayName !== '', 'displayName is missing');
check(typeof manifest.description === 'string' && manifest.description !== '', 'description is missing');
check(typeof manifest.license === 'string' && manifest.license !== '', 'license is missing');
check(exists('LICENSE'), 'editors/vscode/LICENSE is missing (vsce asks for it)');
// The project has no public repository: no invented URL; the packaging script tells vsce so.
check(manifest.repository === undefined || typeof (manifest.repository.url || manifest.repository) === 'string',
      'repository is neither absent nor a URL');
check(/--allow-missing-repository/.test(fs.readFileSync(path.join(extensionDir, 'scripts', 'package.sh'), 'utf8')) ||
        manifest.repository !== undefined,
      'without a repository, scripts/package.sh must pass --allow-missing-repository to vsce');
const vscodeRange = manifest.engines && manifest.engines.vscode;
const engine = /^\^(\d+)\.(\d+)\.(\d+)$/.exec(vscodeRange || '');
check(engine, `engines.vscode ${JSON.stringify(vscodeRange)} is not of the form ^1.x.y`);
if (engine) {
  check(Number(engine[1]) === 1 && Number(engine[2]) >= 82, `engines.vscode ${vscodeRange}: vscode-languageclient 9 needs ^1.82.0 or newer`);
  const types = manifest.devDependencies && manifest.devDependencies['@types/vscode'];
  const typesVersion = /(\d+)\.(\d+)/.exec(types || '');
  if (typesVersion) {
    check(
      Number(typesVersion[1]) === 1 && Number(typesVersion[2]) <= Number(engine[2]),
      `@types/vscode ${types} is newer than engines.vscode ${vscodeRange} (vsce refuses that)`,
    );
  }
}
check(typeof manifest.main === 'string' && exists(manifest.main), `main ${JSON.stringify(manifest.main)} does not exist`);
const readme = exists('README.md') ? fs.readFileSync(inExtension('README.md'), 'utf8') : '';
check(readme.length > 200, 'editors/vscode/README.md is missing or nearly empty (the marketplace page)');
check(!/This is the README for your extension/.test(readme), 'README.md is still the template vsce refuses');
check(!/\]\((?!https?:|#)[^)]+\)|<img[^>]+src="(?!https:)/.test(readme), 'README.md has a relative link or image (vsce cannot rewrite it without a known repository host)');
check(exists('.vscodeignore'), 'editors/vscode/.vscodeignore is missing');
const gitignore = exists('.gitignore') ? fs.readFileSync(inExtension('.gitignore'), 'utf8') : '';
check(/^\/?node_modules\/?$/m.test(gitignore), 'editors/vscode/.gitignore does not ignore node_modules');

// ---- languages and their configuration ----
const contributes = manifest.contributes || {};
const languages = contributes.languages || [];
const languageIds = new Set(languages.map((language) => language.id));
for (const [id, extension] of Object.entries(LANGUAGES)) {
  const language = languages.find((candidate) => candidate.id === id);
  if (!check(language, `language ${id} is not contributed`)) continue;
  check(
    Array.isArray(language.extensions) && language.extensions.length === 1 && language.extensions[0] === extension,
    `language ${id} should have the extension ${extension}, has ${JSON.stringify(language.extensions)}`,
  );
  check(Array.isArray(language.aliases) && language.aliases.length > 0, `language ${id} has no alias (its name in the language picker)`);
  check(exists(language.configuration), `language ${id}: its configuration ${JSON.stringify(language.configuration)} does not exist`);
}
check(languages.length === 6, `${languages.length} languages contributed, not 6`);
const configurations = new Set(languages.map((language) => language.configuration).filter(exists));
for (const configurationFile of configurations) {
  const where = configurationFile;
  const configuration = readJson(inExtension(configurationFile), where);
  if (!configuration) continue;
  check(configuration.comments && configuration.comments.lineComment === '//', `${where}: lineComment is not //`);
  check(
    configuration.comments && JSON.stringify(configuration.comments.blockComment) === '["/*","*/"]',
    `${where}: blockComment is not /* */`,
  );
  const pairs = (configuration.brackets || []).map((pair) => pair.join(''));
  check(pairs.includes('{}') && pairs.includes('()'), `${where}: brackets should include {} and ()`);
  const closing = (configuration.autoClosingPairs || []).map((pair) => (Array.isArray(pair) ? pair.join('') : pair.open + pair.close));
  for (const pair of ['{}', '()', '""']) check(closing.includes(pair), `${where}: no auto-closing pair ${pair}`);
  const markers = configuration.folding && configuration.folding.markers;
  if (check(markers && markers.start && markers.end, `${where}: no folding markers`)) {
    compiles(markers.start, `${where} folding.markers.start`) && check(new RegExp(markers.start).test('  // #region sensors'), `${where}: the folding start marker does not match "// #region"`);
    compiles(markers.end, `${where} folding.markers.end`) && check(new RegExp(markers.end).test('  // #endregion'), `${where}: the folding end marker does not match "// #endregion"`);
  }
  const rules = configuration.indentationRules;
  if (check(rules && rules.increaseIndentPattern && rules.decreaseIndentPattern, `${where}: no indentation rules`)) {
    if (compiles(rules.increaseIndentPattern, `${where} increaseIndentPattern`)) {
      const increase = new RegExp(rules.increaseIndentPattern);
      check(increase.test('skill Screwing {') && increase.test('  parameters {'), `${where}: increaseIndentPattern does not match a line ending in {`);
      check(!increase.test('  parameters { Torque t; }') && !increase.test('  // {'), `${where}: increaseIndentPattern matches a closed block or a comment`);
    }
    if (compiles(rules.decreaseIndentPattern, `${where} decreaseIndentPattern`)) {
      check(new RegExp(rules.decreaseIndentPattern).test('  }'), `${where}: decreaseIndentPattern does not match a line starting with }`);
    }
  }
  for (const rule of configuration.onEnterRules || []) {
    if (rule.beforeText) compiles(rule.beforeText, `${where} onEnterRules.beforeText`);
    if (rule.afterText) compiles(rule.afterText, `${where} onEnterRules.afterText`);
  }
  const wordPattern = typeof configuration.wordPattern === 'string' ? configuration.wordPattern : configuration.wordPattern && configuration.wordPattern.pattern;
  if (check(wordPattern, `${where}: no wordPattern`) && compiles(wordPattern, `${where} wordPattern`)) {
    const words = (text) => text.match(new RegExp(wordPattern, 'g')) || [];
    const seen = JSON.stringify(words('start -> spin (maxTorque = @home, angle = 90 deg, p = 0.7);'));
    check(
      seen === JSON.stringify(['start', 'spin', 'maxTorque', 'home', 'angle', '90', 'deg', 'p', '0.7']),
      `${where}: wordPattern splits a transition into ${seen}`,
    );
  }
}

// ---- grammars ----
const grammars = contributes.grammars || [];
const grammarByScope = new Map();
for (const grammar of grammars) {
  const where = `grammar ${grammar.scopeName}`;
  if (!check(exists(grammar.path), `${where}: ${JSON.stringify(grammar.path)} does not exist`)) continue;
  check(/\.tmLanguage\.json$/.test(grammar.path), `${where}: ${grammar.path} is not a *.tmLanguage.json`);
  const content = readJson(inExtension(grammar.path), where);
  if (!content) continue;
  check(content.scopeName === grammar.scopeName, `${where}: the file says scopeName ${content.scopeName}`);
  grammarByScope.set(grammar.scopeName, content);
  if (grammar.language !== undefined) {
    check(languageIds.has(grammar.language), `${where}: its language ${grammar.language} is not contributed`);
  }
}
for (const [id, extension] of Object.entries(LANGUAGES)) {
  const forLanguage = grammars.filter((grammar) => grammar.language === id);
  check(forLanguage.length === 1, `language ${id}: ${forLanguage.length} grammars, not 1`);
  const expected = `source.lightrocks.${extension.slice(1)}`;
  check(forLanguage.length !== 1 || forLanguage[0].scopeName === expected, `language ${id}: scope ${forLanguage[0] && forLanguage[0].scopeName}, not ${expected}`);
}
// Every include names a rule that exists.
const visit = (node, visitor) => {
  if (Array.isArray(node)) node.forEach((child) => visit(child, visitor));
  else if (node && typeof node === 'object') {
    visitor(node);
    Object.values(node).forEach((child) => visit(child, visitor));
  }
};
for (const [scope, grammar] of grammarByScope) {
  visit(grammar, (node) => {
    if (typeof node.include !== 'string') return;
    const include = node.include;
    if (include === '$self' || include === '$base') return;
    const [target, rule] = include.startsWith('#') ? [scope, include.slice(1)] : include.split('#');
    const other = grammarByScope.get(target);
    if (!check(other, `${scope}: includes ${include}, a scope no contributed grammar has`)) return;
    if (rule !== undefined) check(other.repository && other.repository[rule], `${scope}: includes ${include}, a rule ${target} does not have`);
  });
}

// ---- activation events ----
const events = manifest.activationEvents || [];
for (const event of events) {
  const [kind, ...rest] = event.split(':');
  const argument = rest.join(':');
  switch (kind) {
    case 'onLanguage':
      check(languageIds.has(argument), `activation event ${event}: no such language is contributed`);
      break;
    case 'workspaceContains':
      check(argument !== '' && !/\s/.test(argument), `activation event ${event}: no glob pattern`);
      break;
    case 'onCommand':
      check((contributes.commands || []).some((command) => command.command === argument), `activation event ${event}: no such command is contributed`);
      break;
    case 'onStartupFinished':
    case '*':
      check(argument === '', `activation event ${event}: takes no argument`);
      break;
    default:
      check(false, `activation event ${JSON.stringify(event)} is not of a known kind`);
  }
}
for (const id of Object.keys(LANGUAGES)) check(events.includes(`onLanguage:${id}`), `no activation event onLanguage:${id}`);
check(events.includes('workspaceContains:**/lightrocks.toml'), 'no activation event workspaceContains:**/lightrocks.toml');
check(new Set(events).size === events.length, 'an activation event is listed twice');

// ---- commands: contributed and registered under the same id ----
const clientSources = new Map();
const collectSources = (dir) => {
  for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
    const full = path.join(dir, entry.name);
    if (entry.isDirectory()) collectSources(full);
    else if (entry.name.endsWith('.js')) clientSources.set(path.relative(extensionDir, full), fs.readFileSync(full, 'utf8'));
  }
};
if (exists(manifest.main)) collectSources(path.dirname(inExtension(manifest.main)));
const registered = new Set();
for (const source of clientSources.values()) {
  for (const match of source.matchAll(/registerCommand\(\s*(['"])([^'"]+)\1/g)) registered.add(match[2]);
}
const contributed = (contributes.commands || []).map((command) => command.command);
for (const command of contributes.commands || []) {
  check(/^lightrocks\.[A-Za-z]+$/.test(command.command), `command id ${command.command} is not lightrocks.name`);
  check(typeof command.title === 'string' && command.title !== '', `command ${command.command} has no title`);
  check(command.category === 'LightRocks', `command ${command.command}: category ${command.category}, not LightRocks`);
  check(registered.has(command.command), `command ${command.command} is contributed but the client registers no command of that id`);
}
for (const id of registered) check(contributed.includes(id), `the client registers ${id}, which package.json does not contribute`);
for (const id of COMMANDS) check(contributed.includes(id), `command ${id} is not contributed`);
const titles = Object.fromEntries((contributes.commands || []).map((command) => [command.command, `${command.category}: ${command.title}`]));
check(titles['lightrocks.showNetDiagram'] === 'LightRocks: Show net diagram', `lightrocks.showNetDiagram is titled ${titles['lightrocks.showNetDiagram']}`);
check(titles['lightrocks.verifyProcess'] === 'LightRocks: Verify this process', `lightrocks.verifyProcess is titled ${titles['lightrocks.verifyProcess']}`);
check(titles['lightrocks.showTrace'] === 'LightRocks: Step through the simulation', `lightrocks.showTrace is titled ${titles['lightrocks.showTrace']}`);
for (const [menu, entries] of Object.entries(contributes.menus || {})) {
  for (const entry of entries) check(contributed.includes(entry.command), `menu ${menu} names the command ${entry.command}, which is not contributed`);
}

// ---- settings ----
const properties = (contributes.configuration && contributes.configuration.properties) || {};
check(properties['lightrocks.path'] && properties['lightrocks.path'].type === 'string' && properties['lightrocks.path'].default === 'lightrocks', 'setting lightrocks.path (string, default "lightrocks") is missing');
check(properties['lightrocks.workcell'] && properties['lightrocks.workcell'].type === 'string' && properties['lightrocks.workcell'].default === '', 'setting lightrocks.workcell (string, default "") is missing');
for (const [name, property] of Object.entries(properties)) {
  check(name.startsWith('lightrocks.'), `setting ${name} is not under lightrocks.`);
  check(property.description || property.markdownDescription, `setting ${name} has no description`);
}

// ---- dependencies: what the client requires ships in the vsix ----
const dependencies = manifest.dependencies || {};
const devDependencies = manifest.devDependencies || {};
check(/^[\^~]?9\./.test(dependencies['vscode-languageclient'] || ''), `vscode-languageclient should be a 9.x dependency, is ${dependencies['vscode-languageclient']}`);
for (const tool of ['@vscode/vsce', 'vscode-textmate', 'vscode-oniguruma']) check(devDependencies[tool], `devDependency ${tool} is missing`);
for (const [file, source] of clientSources) {
  for (const match of source.matchAll(/require\(\s*(['"])([^'"]+)\1\s*\)/g)) {
    const name = match[2];
    if (name === 'vscode' || name.startsWith('.') || builtinModules.includes(name) || name.startsWith('node:')) continue;
    const packageName = name.startsWith('@') ? name.split('/').slice(0, 2).join('/') : name.split('/')[0];
    check(dependencies[packageName], `${file} requires ${name}, but ${packageName} is no dependency (it would be missing from the vsix)`);
  }
  check(source.startsWith('// @ts-check'), `${file} does not start with // @ts-check`);
}
check(manifest.scripts && manifest.scripts.package, 'no npm script "package"');
const packageScript = inExtension('scripts/package.sh');
check(fs.existsSync(packageScript) && (fs.statSync(packageScript).mode & 0o111) !== 0, 'scripts/package.sh is missing or not executable');

// ---- the lock file agrees with the manifest (npm ci refuses otherwise) ----
const lock = readJson(inExtension('package-lock.json'), 'lock file');
if (lock) {
  check(lock.lockfileVersion >= 2, `package-lock.json has lockfileVersion ${lock.lockfileVersion}`);
  const rootPackage = (lock.packages && lock.packages['']) || {};
  check(lock.name === manifest.name && lock.version === manifest.version, 'package-lock.json names another name or version than package.json');
  check(JSON.stringify(rootPackage.dependencies || {}) === JSON.stringify(dependencies), 'package-lock.json has other dependencies than package.json: run npm install');
  check(JSON.stringify(rootPackage.devDependencies || {}) === JSON.stringify(devDependencies), 'package-lock.json has other devDependencies than package.json: run npm install');
  for (const name of [...Object.keys(dependencies), ...Object.keys(devDependencies)]) {
    check(lock.packages && lock.packages[`node_modules/${name}`], `package-lock.json does not lock ${name}`);
  }
  const client = lock.packages && lock.packages['node_modules/vscode-languageclient'];
  check(client && /^9\./.test(client.version), `package-lock.json locks vscode-languageclient ${client && client.version}, not 9.x`);
}

finish();

function finish() {
  console.log(`manifest: ${checks} checks of editors/vscode/package.json and the files it names`);
  if (failures.length > 0) {
    for (const failure of failures) console.log(`FAIL: ${failure}`);
    console.log(`manifest: FAILED (${failures.length} failures)`);
    process.exit(1);
  }
  console.log('manifest: OK');
  process.exit(0);
}
