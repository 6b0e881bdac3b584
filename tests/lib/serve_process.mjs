// `hstsim serve` as the Node tests start and stop it: spawned with the arguments given, ready when
// its first line (the address) is out; stopped with SIGTERM, SIGKILL after 5 s.

import { spawn } from 'node:child_process';

/// Resolves with {proc, line, stderr()} once the first stdout line is out; rejects naming the
/// output when the server exits first or says nothing for 10 s.
export function startServe(binary, args) {
  const proc = spawn(binary, ['serve', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  proc.stderr.on('data', (d) => { stderr += d; });
  return new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => {
      proc.kill('SIGKILL');  // not left behind
      reject(new Error(`hstsim serve printed no address in 10 s: ${out} ${stderr}`));
    }, 10000);
    proc.stdout.on('data', (d) => {
      out += d;
      const nl = out.indexOf('\n');
      if (nl >= 0) { clearTimeout(timer); resolve({ proc, line: out.slice(0, nl), stderr: () => stderr }); }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`hstsim serve exited with ${code}: ${stderr}`)); });
  });
}

/// Ends a process this test started, and waits until it has.
export async function stopProcess(proc) {
  if (!proc || proc.exitCode !== null || proc.signalCode !== null) return;
  const exited = new Promise((resolve) => proc.once('exit', resolve));
  proc.kill('SIGTERM');
  const t = setTimeout(() => proc.kill('SIGKILL'), 5000);
  await exited;
  clearTimeout(t);
}
