// Runs the Khronos glTF-Validator on one .gltf or .glb file and prints a one-line JSON summary:
//   {"file", "validatorVersion", "numErrors", "numWarnings", "numInfos", "numHints",
//    "errorCodes": {code: count}, "animationErrors": count}
// errorCodes counts error-severity messages by code; animationErrors counts error-severity
// messages whose JSON pointer starts with "/animations".
// Usage: node tools/validator/validate.mjs FILE [--report]   (--report adds the full report)
// Exit status: 0 when the file could be validated, whatever issues it has; 1 when the file or one
// of its external resources could not be read or the validator rejected the input (unknown
// format); 2 on a usage error.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const kSeverityError = 0;

async function main(argv) {
  const args = argv.filter((a) => a !== '--report');
  const want_report = args.length !== argv.length;
  if (args.length !== 1) {
    process.stderr.write('usage: node tools/validator/validate.mjs FILE [--report]\n');
    return 2;
  }
  const file = path.resolve(args[0]);
  const folder = path.dirname(file);

  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (err) {
    process.stderr.write(`validate: cannot read ${args[0]}: ${err.message}\n`);
    return 1;
  }

  // A missing external resource is an error in the report (and a failed read of the input
  // above is our own failure), so loads here only resolve URIs relative to the input's folder.
  const externalResourceFunction = async (uri) => {
    const resource = path.resolve(folder, decodeURIComponent(uri));
    return new Uint8Array(await readFile(resource));
  };

  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0, // unlimited: the counts below must see every message
      writeTimestamp: false,
      externalResourceFunction,
    });
  } catch (err) {
    process.stderr.write(`validate: validator failed on ${args[0]}: ${err}\n`);
    return 1;
  }

  const issues = report.issues;
  const error_codes = {};
  let animation_errors = 0;
  for (const message of issues.messages) {
    if (message.severity !== kSeverityError) continue;
    error_codes[message.code] = (error_codes[message.code] || 0) + 1;
    if (typeof message.pointer === 'string' && message.pointer.startsWith('/animations')) {
      animation_errors += 1;
    }
  }
  // Sorted keys: the output is deterministic for diffing.
  const sorted_codes = {};
  for (const code of Object.keys(error_codes).sort()) sorted_codes[code] = error_codes[code];

  const summary = {
    file: args[0],
    validatorVersion: report.validatorVersion,
    numErrors: issues.numErrors,
    numWarnings: issues.numWarnings,
    numInfos: issues.numInfos,
    numHints: issues.numHints,
    errorCodes: sorted_codes,
    animationErrors: animation_errors,
  };
  if (want_report) summary.report = report;
  process.stdout.write(JSON.stringify(summary) + '\n');
  return 0;
}

process.exitCode = await main(process.argv.slice(2));
