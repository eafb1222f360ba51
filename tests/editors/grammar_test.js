// The TextMate grammars of editors/vscode on every shipped model: each file under models/
// (models/examples/faulty too) is tokenised with the grammar of its language, as VS Code does
// it (vscode-textmate with the Oniguruma regex engine). Outside models/examples/faulty no token
// may be `invalid.*` and no character may be left without a scope of its own; key constructs
// get the scopes the grammar promises; a few snippets check the `invalid.*` markers.
//
//   node tests/editors/grammar_test.js
//
// vscode-textmate and vscode-oniguruma are devDependencies of editors/vscode; they are found
// in LR_NODE_MODULES (a node_modules folder; grammar_test.sh sets it) or else in
// editors/vscode/node_modules.
'use strict';

const fs = require('fs');
const path = require('path');
const { createRequire } = require('module');

const root = path.resolve(__dirname, '..', '..');
const extensionDir = path.join(root, 'editors', 'vscode');
const modelsDir = path.join(root, 'models');
const faultyDir = path.join(modelsDir, 'examples', 'faulty');

const requireDeps = createRequire(
  process.env.LR_NODE_MODULES
    ? path.join(path.resolve(process.env.LR_NODE_MODULES), '..', 'resolve-from-here.js')
    : path.join(extensionDir, 'package.json'),
);
const textmate = requireDeps('vscode-textmate');
const oniguruma = requireDeps('vscode-oniguruma');

const failures = [];
const fail = (text) => failures.push(text);

async function main() {
  const manifest = JSON.parse(fs.readFileSync(path.join(extensionDir, 'package.json'), 'utf8'));
  const grammarFiles = new Map(); // scopeName -> file
  const scopeOfLanguage = new Map(); // language id -> scopeName
  for (const grammar of manifest.contributes.grammars) {
    grammarFiles.set(grammar.scopeName, path.join(extensionDir, grammar.path));
    if (grammar.language) scopeOfLanguage.set(grammar.language, grammar.scopeName);
  }
  const scopeOfExtension = new Map(); // '.skill' -> 'source.lightrocks.skill'
  for (const language of manifest.contributes.languages) {
    for (const extension of language.extensions) scopeOfExtension.set(extension, scopeOfLanguage.get(language.id));
  }

  const wasm = fs.readFileSync(requireDeps.resolve('vscode-oniguruma/release/onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async (scopeName) => {
      const file = grammarFiles.get(scopeName);
      if (!file) {
        fail(`a grammar includes the unknown scope ${scopeName}`);
        return null;
      }
      return textmate.parseRawGrammar(fs.readFileSync(file, 'utf8'), file);
    },
  });
  const grammars = new Map();
  for (const scopeName of new Set(scopeOfExtension.values())) {
    const grammar = await registry.loadGrammar(scopeName);
    if (!grammar) throw new Error(`cannot load the grammar ${scopeName}`);
    grammars.set(scopeName, grammar);
  }

  /** Tokens of a text: per line, { text, scopes } with the covered characters. */
  const tokenize = (grammar, text) => {
    let stack = textmate.INITIAL;
    return text.split(/\r?\n/).map((line) => {
      const result = grammar.tokenizeLine(line, stack);
      stack = result.ruleStack;
      return result.tokens.map((token) => ({
        text: line.slice(token.startIndex, token.endIndex),
        start: token.startIndex,
        scopes: token.scopes,
      }));
    });
  };

  // ---- every shipped model ----
  const files = [];
  const walk = (dir) => {
    for (const entry of fs.readdirSync(dir, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
      const full = path.join(dir, entry.name);
      if (entry.isDirectory()) walk(full);
      else if (scopeOfExtension.has(path.extname(entry.name))) files.push(full);
    }
  };
  walk(modelsDir);
  const counts = { files: 0, faulty: 0, tokens: 0, lines: 0 };
  const perLanguage = new Map();
  const tokensOf = new Map(); // relative path -> tokens
  for (const file of files) {
    const relative = path.relative(root, file);
    const scopeName = scopeOfExtension.get(path.extname(file));
    const faulty = file.startsWith(faultyDir + path.sep);
    const lines = tokenize(grammars.get(scopeName), fs.readFileSync(file, 'utf8'));
    tokensOf.set(relative, lines);
    counts.files += 1;
    if (faulty) counts.faulty += 1;
    perLanguage.set(scopeName, (perLanguage.get(scopeName) || 0) + 1);
    lines.forEach((tokens, index) => {
      counts.lines += 1;
      for (const token of tokens) {
        counts.tokens += 1;
        if (token.scopes[0] !== scopeName) fail(`${relative}:${index + 1}: token ${JSON.stringify(token.text)} has the root scope ${token.scopes[0]}, not ${scopeName}`);
        if (faulty) continue;
        const invalid = token.scopes.find((scope) => scope.startsWith('invalid'));
        if (invalid) fail(`${relative}:${index + 1}:${token.start + 1}: ${JSON.stringify(token.text)} is ${invalid}`);
        if (token.scopes.length === 1 && token.text.trim() !== '') {
          fail(`${relative}:${index + 1}:${token.start + 1}: ${JSON.stringify(token.text)} has no scope of its own`);
        }
      }
    });
  }
  for (const extension of scopeOfExtension.keys()) {
    if (![...files].some((file) => file.endsWith(extension))) fail(`no shipped model has the extension ${extension}`);
  }

  // ---- key constructs of the shipped models ----
  let assertions = 0;
  /**
   * On the first line of `file` that contains `line`, the first `token` at or after where
   * `line` starts (a whole token, or the start of one) has a scope starting with `scope`.
   */
  const expectIn = (lines, where, line, token, scope) => {
    assertions += 1;
    const index = lines.findIndex((tokens) => tokens.map((t) => t.text).join('').includes(line));
    if (index < 0) return fail(`${where}: no line contains ${JSON.stringify(line)}`);
    const text = lines[index].map((t) => t.text).join('');
    const from = text.indexOf(line);
    const at = text.indexOf(token, from);
    if (at < 0 || at >= from + line.length) return fail(`${where}: ${JSON.stringify(token)} is not in ${JSON.stringify(line)}`);
    const found = lines[index].find((t) => t.start <= at && at < t.start + t.text.length);
    const describe = found ? `${JSON.stringify(found.text)} [${found.scopes.join(' ')}]` : 'nothing';
    if (!found || found.start !== at || !found.text.startsWith(token)) {
      return fail(`${where}:${index + 1}: ${JSON.stringify(token)} is not one token in ${JSON.stringify(line)}: found ${describe}`);
    }
    if (found.text !== token) return fail(`${where}:${index + 1}: expected the token ${JSON.stringify(token)}, found ${describe}`);
    if (!found.scopes.some((s) => s === scope || s.startsWith(scope + '.'))) {
      fail(`${where}:${index + 1}: ${JSON.stringify(token)} in ${JSON.stringify(line)} should be ${scope}, is ${describe}`);
    }
  };
  const expect = (relative, line, token, scope) => {
    const lines = tokensOf.get(relative);
    if (!lines) return fail(`${relative} is not among the tokenised models`);
    expectIn(lines, relative, line, token, scope);
  };
  const screwing = 'models/assembly/screwing/Screwing.skill';
  expect(screwing, '// Tighten a held screw', '//', 'punctuation.definition.comment');
  expect(screwing, '// Tighten a held screw', " Tighten a held screw in its thread, regrasping after each full turn (the paper's skill)", 'comment.line.double-slash.lightrocks');
  expect(screwing, 'package assembly.screwing;', 'package', 'keyword.other.package.lightrocks');
  expect(screwing, 'package assembly.screwing;', 'screwing', 'entity.name.namespace.lightrocks');
  expect(screwing, 'skill Screwing {', 'skill', 'storage.type.skill.lightrocks');
  expect(screwing, 'skill Screwing {', 'Screwing', 'entity.name.type.skill.lightrocks');
  expect(screwing, 'Torque torque = 2 Nm;', 'Torque', 'support.type.builtin.lightrocks');
  expect(screwing, 'Torque torque = 2 Nm;', 'torque', 'variable.parameter.lightrocks');
  expect(screwing, 'Torque torque = 2 Nm;', '2', 'constant.numeric.integer.lightrocks');
  expect(screwing, 'Torque torque = 2 Nm;', 'Nm', 'keyword.other.unit.lightrocks');
  expect(screwing, 'outcomes fixed, failed;', 'outcomes', 'keyword.other.outcomes.lightrocks');
  expect(screwing, 'outcomes fixed, failed;', 'failed', 'variable.other.enummember.outcome.lightrocks');
  expect(screwing, 'RotateBack back;', 'RotateBack', 'entity.name.type.lightrocks');
  expect(screwing, 'RotateBack back;', 'back', 'variable.other.node.lightrocks');
  expect(screwing, 'start -> spin', 'start', 'keyword.control.start.lightrocks');
  expect(screwing, 'start -> spin', '->', 'keyword.operator.transition.lightrocks');
  expect(screwing, 'release -> back (angle = 90 deg);', 'angle', 'variable.parameter.assignment.lightrocks');
  expect(screwing, 'release -> back (angle = 90 deg);', '90', 'constant.numeric.integer.lightrocks');
  expect(screwing, 'release -> back (angle = 90 deg);', 'deg', 'keyword.other.unit.lightrocks');
  expect(screwing, 'spin:tightened -> fixed;', 'spin', 'variable.other.node.lightrocks');
  expect(screwing, 'release -> back (angle = 90 deg);', 'release', 'variable.other.node.lightrocks');
  expect(screwing, 'spin:tightened -> fixed;', 'tightened', 'variable.other.enummember.outcome.lightrocks');

  const spin = 'models/assembly/screwing/Spin.action';
  expect(spin, 'import lbr.*;', 'import', 'keyword.other.import.lightrocks');
  expect(spin, 'import lbr.*;', 'lbr', 'entity.name.namespace.lightrocks');
  expect(spin, 'import lbr.*;', '*', 'keyword.operator.wildcard.lightrocks');
  expect(spin, 'action Spin {', 'action', 'storage.type.action.lightrocks');
  expect(spin, 'RotationalStiffness stiffness = 300 Nm/rad;', 'Nm/rad', 'keyword.other.unit.lightrocks');
  expect(spin, 'execution {', 'execution', 'keyword.other.section.lightrocks');
  expect(spin, 'arm.spin(angle, maxTorque, stiffness);', 'spin', 'entity.name.function.call.lightrocks');
  expect(spin, 'entry: arm.externalForce() < 20 N;', 'entry', 'keyword.control.rule.lightrocks');
  expect(spin, 'entry: arm.externalForce() < 20 N;', 'N', 'keyword.other.unit.lightrocks');
  expect(spin, 'exit tightened (p = 0.7)', 'exit', 'keyword.control.exit.lightrocks');
  expect(spin, 'exit tightened (p = 0.7)', 'tightened', 'variable.other.enummember.outcome.lightrocks');
  expect(spin, 'exit tightened (p = 0.7)', 'p', 'variable.parameter.assignment.lightrocks');
  expect(spin, 'exit tightened (p = 0.7)', '0.7', 'constant.numeric.decimal.lightrocks');
  expect(spin, 'arm.rotated() >= angle && arm.torque()', '&&', 'keyword.operator.logical.lightrocks');
  expect(spin, 'arm.torque() >= maxTorque;', '>=', 'keyword.operator.comparison.lightrocks');

  const assembly = 'models/assembly/screwing/ScrewAssembly.process';
  expect(assembly, 'process ScrewAssembly {', 'process', 'storage.type.process.lightrocks');
  expect(assembly, 'start -> first (aboveScrew = @aboveScrew', '@', 'punctuation.definition.variable.pose.lightrocks');
  expect(assembly, 'start -> first (aboveScrew = @aboveScrew', 'aboveScrew', 'variable.parameter.assignment.lightrocks');
  expect(assembly, '@aboveScrew,', 'aboveScrew', 'variable.other.constant.pose.lightrocks');
  expect(assembly, 'first:notPlaced ->', 'notPlaced', 'variable.other.enummember.outcome.lightrocks');

  expect('models/assembly/conveyor/TransferBox.task', 'task TransferBox {', 'task', 'storage.type.task.lightrocks');

  const lbr = 'models/lbr/LBR.cd';
  expect(lbr, '<<robot>> classdiagram LBR {', '<<', 'punctuation.definition.stereotype.begin.lightrocks');
  expect(lbr, '<<robot>> classdiagram LBR {', 'robot', 'support.constant.stereotype.lightrocks');
  expect(lbr, '<<robot>> classdiagram LBR {', '>>', 'punctuation.definition.stereotype.end.lightrocks');
  expect(lbr, '<<robot>> classdiagram LBR {', 'classdiagram', 'storage.type.classdiagram.lightrocks');
  expect(lbr, '<<robot>> classdiagram LBR {', 'LBR', 'entity.name.type.classdiagram.lightrocks');
  expect(lbr, '<<ptp>> void moveTo(Pose target, Velocity speed);', 'ptp', 'meta.stereotype.lightrocks');
  expect(lbr, '<<ptp>> void moveTo(Pose target, Velocity speed);', 'void', 'storage.type.primitive.lightrocks');
  expect(lbr, '<<ptp>> void moveTo(Pose target, Velocity speed);', 'moveTo', 'entity.name.function.method.lightrocks');
  expect(lbr, '<<ptp>> void moveTo(Pose target, Velocity speed);', 'Pose', 'support.type.builtin.lightrocks');
  expect(lbr, '<<ptp>> void moveTo(Pose target, Velocity speed);', 'target', 'variable.parameter.lightrocks');
  expect(lbr, '<<compliant, axisX>>', 'axisX', 'support.constant.stereotype.lightrocks');
  expect(lbr, '<<grasp>> void grip(Workpiece part, Force force);', 'Workpiece', 'entity.name.type.lightrocks');
  expect(lbr, 'interface Gripper {', 'interface', 'storage.type.interface.lightrocks');
  expect(lbr, 'interface Gripper {', 'Gripper', 'entity.name.type.interface.lightrocks');
  expect('models/domain/Assembly.cd', 'interface Screw extends Workpiece {', 'extends', 'storage.modifier.extends.lightrocks');
  expect('models/domain/Assembly.cd', 'interface Screw extends Workpiece {', 'Workpiece', 'entity.other.inherited-class.lightrocks');

  const cell = 'models/cells/ScrewCell.workcell';
  expect(cell, 'workcell ScrewCell {', 'workcell', 'storage.type.workcell.lightrocks');
  expect(cell, 'robot lbr urdf "../robots/iiwa14.urdf"', 'robot', 'keyword.other.workcell.lightrocks');
  expect(cell, 'robot lbr urdf "../robots/iiwa14.urdf"', 'lbr', 'entity.name.variable.body.lightrocks');
  expect(cell, 'robot lbr urdf "../robots/iiwa14.urdf"', 'urdf', 'keyword.other.workcell.lightrocks');
  expect(cell, 'robot lbr urdf "../robots/iiwa14.urdf"', '../robots/iiwa14.urdf', 'string.quoted.double.lightrocks');
  expect(cell, 'base (0 m, 0 m, 0.9 m);', '0.9', 'constant.numeric.decimal.lightrocks');
  expect(cell, 'base (0 m, 0 m, 0.9 m);', 'm', 'keyword.other.unit.lightrocks');
  expect(cell, 'cylinder post radius 30 mm length 0.3 m at', 'length', 'keyword.other.workcell.lightrocks');
  expect(cell, 'cylinder post radius 30 mm length 0.3 m at', 'mm', 'keyword.other.unit.lightrocks');
  expect(cell, 'object cylinder screw radius', 'screw', 'entity.name.variable.body.lightrocks');
  expect(cell, 'pose home joints (0 deg', 'home', 'variable.other.constant.pose.lightrocks');
  expect(cell, 'bind Arm -> lbr;', 'Arm', 'entity.name.type.interface.lightrocks');

  // ---- snippets: the invalid markers, and what must not be one ----
  const snippet = (extension, text, line, token, scope) => {
    const lines = tokenize(grammars.get(scopeOfExtension.get(extension)), text);
    expectIn(lines, `snippet ${JSON.stringify(text)}`, line, token, scope);
  };
  const noInvalid = (extension, text) => {
    assertions += 1;
    for (const tokens of tokenize(grammars.get(scopeOfExtension.get(extension)), text)) {
      for (const token of tokens) {
        if (token.scopes.some((scope) => scope.startsWith('invalid'))) fail(`snippet ${JSON.stringify(text)}: ${JSON.stringify(token.text)} is ${token.scopes.join(' ')}`);
      }
    }
  };
  snippet('.skill', 'Torque torque = 2 Nmm;', '2 Nmm', 'Nmm', 'invalid.illegal.unit.lightrocks');
  snippet('.skill', 'x = 2 speed;', '2 speed', 'speed', 'invalid.illegal.unit.lightrocks');
  snippet('.skill', 'x = 2speed;', '2speed', 'speed', 'invalid.illegal.unit.lightrocks');
  snippet('.action', 'entry: a & b;', '& b', '&', 'invalid.illegal.operator.lightrocks');
  snippet('.action', 'entry: a | b;', '| b', '|', 'invalid.illegal.operator.lightrocks');
  snippet('.action', 'entry: a #b;', '#b', '#', 'invalid.illegal.character.lightrocks');
  snippet('.action', 'entry: größe;', 'ö', 'ö', 'invalid.illegal.character.lightrocks');
  snippet('.workcell', 'mesh m file "a\\qb" at (0, 0, 0);', '\\q', '\\q', 'invalid.illegal.unknown-escape.lightrocks');
  snippet('.workcell', 'mesh m file "a\\"b" at (0, 0, 0);', '\\"', '\\"', 'constant.character.escape.lightrocks');
  snippet('.workcell', 'mesh m file "open', '"open', '"open', 'invalid.illegal.unclosed-string.lightrocks');
  snippet('.skill', '/* a /* b */ c', '/* a', '/*', 'comment.block.lightrocks');
  snippet('.skill', '/* a /* b */ c', ' c', 'c', 'variable.other.readwrite.lightrocks');
  snippet('.skill', '/* one\n   two */ skill', '   two */', '   two ', 'comment.block.lightrocks');
  snippet('.skill', '/* one\n   two */ skill', '   two */', '*/', 'punctuation.definition.comment.lightrocks');
  snippet('.skill', '/* one\n   two */ skill', 'skill', 'skill', 'storage.type.skill.lightrocks');
  snippet('.action', 'duration 0.5s;', '0.5s', 's', 'keyword.other.unit.lightrocks');
  snippet('.action', 'x = 10 mm/s;', 'mm/s', 'mm/s', 'keyword.other.unit.lightrocks');
  snippet('.action', 'x = 10 m/t;', 'm/t', 'm', 'keyword.other.unit.lightrocks');
  snippet('.action', 'x = 10 m/t;', 'm/t', '/', 'keyword.operator.arithmetic.lightrocks');
  snippet('.action', 'x = 2.5e-3 s;', '2.5e-3', '2.5e-3', 'constant.numeric.decimal.lightrocks');
  snippet('.action', 'x = 1E6;', '1E6', '1E6', 'constant.numeric.decimal.lightrocks');
  snippet('.action', 'x = true;', 'true', 'true', 'constant.language.boolean.true.lightrocks');
  snippet('.workcell', 'sphere ball radius 2 cm at (0 m, 0 m, 0.3 m at);', '2 cm at', 'at', 'keyword.other.workcell.lightrocks');
  snippet('.workcell', 'mesh part file "p.stl" scale 0.001 at (0 m, 0 m, 0 m);', '0.001 at', 'at', 'keyword.other.workcell.lightrocks');
  snippet('.workcell', 'allow "link-5" with "link-7";', 'with', 'with', 'keyword.other.workcell.lightrocks');
  snippet('.cd', '<<robot>> classdiagram X { interface T; }', 'T', 'T', 'entity.name.type.interface.lightrocks');
  noInvalid('.workcell', 'mesh part file "p.stl" scale 0.001 at (0 m, 0 m, 0 m);');
  noInvalid('.workcell', 'tool hand urdf "h.urdf" mount panda_link8 rpy (0 deg, 0 deg, -45 deg) tcp (0 m, 0 m, 0.1034 m);');
  noInvalid('.skill', 'start -> approach (target = @home, speed = part.diameter() / 1 s);');
  noInvalid('.action', 'exit pulled (p = 0.05): arm.externalForce() <= -20 N || !gripper.holding();');
  noInvalid('.cd', '// #region Sensors\n/* a\n * b */\n// #endregion');

  const languages = [...perLanguage.entries()].map(([scope, n]) => `${scope.replace('source.lightrocks.', '')} ${n}`).join(', ');
  console.log(`grammar: ${counts.files} model files tokenised (${languages}; ${counts.faulty} of them in models/examples/faulty), ${counts.lines} lines, ${counts.tokens} tokens checked, ${assertions} scope assertions`);
  if (failures.length > 0) {
    for (const failure of failures) console.log(`FAIL: ${failure}`);
    console.log(`grammar: FAILED (${failures.length} failures)`);
    process.exit(1);
  }
  console.log('grammar: OK');
}

main().catch((error) => {
  console.log(`FAIL: ${error && error.stack ? error.stack : error}`);
  process.exit(1);
});
