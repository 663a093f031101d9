#!/usr/bin/env node
// Validates glTF 2.0 files with the Khronos glTF Validator (npm gltf-validator).
// usage: node validate.js FILE.glb|FILE.gltf ...
// Prints every issue (severity, code, pointer, message) and a summary line per
// file; exits 1 when any file has an error, 2 on usage/IO problems, else 0.
// Warnings and infos are printed but do not fail.
'use strict';
const fs = require('fs');
const path = require('path');
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed: npm ci --prefix tests/gltf_validator');
  process.exit(2);
}

const kSeverity = ['error', 'warning', 'info', 'hint'];

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // unlimited
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  });
  for (const m of report.issues.messages) {
    console.log(`${file}: ${kSeverity[m.severity] || m.severity}: ${m.code}: ${m.pointer || ''}: ${m.message}`);
  }
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  return i.numErrors;
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate.js FILE.glb|FILE.gltf ...');
    process.exit(2);
  }
  let errors = 0;
  for (const f of files) {
    try {
      errors += await validate(f);
    } catch (e) {
      console.error(`${f}: ${e}`);
      process.exit(2);
    }
  }
  process.exit(errors > 0 ? 1 : 0);
})();
