-- A round trip through the real language server in Neovim (0.7 or newer), with the client
-- started by editors/nvim/lightrocks.lua:
--
--   1. open LR_MODEL; the server attaches and publishes its first diagnostics: none an error;
--   2. replace LR_FIND by LR_REPLACE in the buffer (not on disk): a diagnostic LR_CODE appears;
--   3. ask for the code actions at its range, with it in the context; apply the first quick
--      fix's WorkspaceEdit;
--   4. the diagnostics no longer have LR_CODE, and the buffer holds LR_FIND again.
--
--   LIGHTROCKS=build/cli/lightrocks LR_MODEL=/tmp/x/models/assembly/screwing/Screwing.skill \
--     nvim --headless -u NONE -i NONE -n -c "luafile tests/editors/nvim_roundtrip.lua"
--
-- Environment: LIGHTROCKS (the server executable, started as `$LIGHTROCKS lsp`), LR_MODEL (the
-- model file), LR_FIND (default `= 2 Nm;`), LR_REPLACE (default `= 2 Nmm;`), LR_CODE (default
-- LR004), LR_TIMEOUT_MS (the wait for each step, default 10000; the first diagnostics get
-- three times as long, the server loads the models first). One line per step; `:qa!` (exit
-- code 0) when all passed, `:cquit 1` at the first failure, after the diagnostics seen so far
-- and the end of the LSP log.

local function say(line)
  io.stdout:write(line .. '\n')
  io.stdout:flush()
end

local failed = false
local function quit_failure()
  failed = true
  io.stdout:flush()
  vim.cmd('cquit 1')
end

local function env(name, default)
  local value = os.getenv(name)
  if value == nil or value == '' then
    return default
  end
  return value
end

local script_dir = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h')
local source_dir = vim.fn.fnamemodify(script_dir .. '/../..', ':p'):gsub('/$', '')
local server = env('LIGHTROCKS', nil)
local model = env('LR_MODEL', nil)
local find = env('LR_FIND', '= 2 Nm;')
local replace = env('LR_REPLACE', '= 2 Nmm;')
local code = env('LR_CODE', 'LR004')
local timeout = tonumber(env('LR_TIMEOUT_MS', '10000'))

-- Everything the server published, in order: { fname, version, diagnostics }.
local published = {}
local last_publish = nil
local exited = nil

local function realpath(path)
  return vim.loop.fs_realpath(path) or path
end

local function diagnostics_text(list)
  local lines = {}
  for _, d in ipairs(list or {}) do
    local start = (d.range or {}).start or {}
    table.insert(lines, string.format('    %d:%d severity %s [%s] %s', (start.line or -1) + 1, (start.character or -1) + 1,
      tostring(d.severity), tostring(d.code), tostring(d.message):gsub('\n', ' ')))
  end
  if #lines == 0 then
    return '    (none)'
  end
  return table.concat(lines, '\n')
end

local function dump_state()
  say(string.format('  %d publishDiagnostics received:', #published))
  for index, entry in ipairs(published) do
    say(string.format('  #%d %s (version %s):', index, entry.fname, tostring(entry.version)))
    say(diagnostics_text(entry.diagnostics))
  end
  if exited then
    say(string.format('  the server exited with code %s, signal %s', tostring(exited.code), tostring(exited.signal)))
  end
  local log = vim.lsp.get_log_path and vim.lsp.get_log_path()
  if log and vim.fn.filereadable(log) == 1 then
    local lines = vim.fn.readfile(log)
    say(string.format('  the last lines of the LSP log %s:', log))
    for i = math.max(1, #lines - 30), #lines do
      say('    ' .. lines[i])
    end
  end
end

local function fail(message)
  say('FAIL: ' .. message)
  dump_state()
  quit_failure()
  error('lightrocks-roundtrip-failed', 0)
end

local function step(text)
  say('step: ' .. text)
end

--- Waits until `condition()` is true, at most `ms`; fails with `what` when it is not.
local function wait_for(ms, what, condition)
  local ok = vim.wait(ms, function()
    return exited ~= nil or condition()
  end, 20)
  if exited ~= nil and not condition() then
    fail(what .. ': the server exited')
  end
  if not ok then
    fail(string.format('%s: not within %d ms', what, ms))
  end
end

-- The answers of buf_request_sync per client: Neovim 0.7 calls the error `error`, newer `err`.
local function first_answer(answers)
  for _, answer in pairs(answers or {}) do
    return answer.result, answer.err or answer.error
  end
  return nil, nil
end

local function clients_of(bufnr)
  if vim.lsp.get_clients then
    return vim.lsp.get_clients({ bufnr = bufnr })
  end
  local list = {}
  for _, client in pairs(vim.lsp.buf_get_clients(bufnr)) do
    table.insert(list, client)
  end
  return list
end

local function main()
  if server == nil then
    fail('LIGHTROCKS (the server executable) is not set')
  end
  if model == nil or vim.fn.filereadable(model) ~= 1 then
    fail('LR_MODEL is not set or not a readable file: ' .. tostring(model))
  end
  if vim.fn.executable(server) ~= 1 then
    fail('LIGHTROCKS is not executable: ' .. server)
  end
  say(string.format('nvim %s, server %s, model %s', tostring(vim.version and vim.version() and
    string.format('%d.%d.%d', vim.version().major, vim.version().minor, vim.version().patch)), server, model))
  if vim.lsp.set_log_level then
    vim.lsp.set_log_level('warn')
  end

  local lightrocks = dofile(source_dir .. '/editors/nvim/lightrocks.lua')
  local default_publish = vim.lsp.handlers['textDocument/publishDiagnostics']
  lightrocks.setup({
    cmd = { server, 'lsp' },
    config = {
      handlers = {
        ['textDocument/publishDiagnostics'] = function(err, result, ctx, config)
          if result and result.uri then
            last_publish = vim.loop.now()
            table.insert(published, {
              fname = realpath(vim.uri_to_fname(result.uri)),
              version = result.version,
              diagnostics = result.diagnostics or {},
            })
          end
          return default_publish(err, result, ctx, config)
        end,
      },
      on_exit = function(exit_code, signal)
        exited = { code = exit_code, signal = signal }
      end,
    },
  })

  -- 1. Open the model: filetype, client, first diagnostics.
  vim.cmd('edit ' .. vim.fn.fnameescape(model))
  local bufnr = vim.api.nvim_get_current_buf()
  local fname = realpath(vim.api.nvim_buf_get_name(bufnr))
  local extension = vim.fn.fnamemodify(fname, ':e')
  local expected_filetype = lightrocks.filetypes[extension]
  if vim.bo[bufnr].filetype ~= expected_filetype then
    fail(string.format('the filetype of %s is %q, not %q', fname, vim.bo[bufnr].filetype, tostring(expected_filetype)))
  end
  step(string.format('opened %s as filetype %s; root folder %s', fname, vim.bo[bufnr].filetype, lightrocks.root_dir(fname)))

  wait_for(timeout, 'the server attaches to the buffer', function()
    for _, client in ipairs(clients_of(bufnr)) do
      if client.name == 'lightrocks' and client.initialized ~= false then
        return true
      end
    end
    return false
  end)
  local client = clients_of(bufnr)[1]
  step(string.format('the server attached (client %d)', client.id))

  local function latest()
    for index = #published, 1, -1 do
      if published[index].fname == fname then
        return published[index], index
      end
    end
    return nil, 0
  end
  -- The first check of the models is done when the model's diagnostics arrive; a server that
  -- publishes nothing for a clean file has published the others' by then (and then 1 s of quiet).
  wait_for(3 * timeout, 'the first diagnostics of the model', function()
    return latest() ~= nil or (last_publish ~= nil and vim.loop.now() - last_publish > 1000)
  end)
  local first = latest() or { diagnostics = {} }
  if latest() == nil then
    step(string.format('no diagnostics published for the model (%d for other files): taken as none', #published))
  end
  local errors = {}
  for _, d in ipairs(first.diagnostics) do
    if d.severity == 1 then
      table.insert(errors, d)
    end
  end
  if #errors > 0 then
    fail(string.format('the first diagnostics have %d errors:\n%s', #errors, diagnostics_text(errors)))
  end
  step(string.format('first diagnostics: %d, no error', #first.diagnostics))

  -- 2. The mistake.
  local original = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  local text = table.concat(original, '\n')
  local at = text:find(find, 1, true)
  if not at then
    fail(string.format('LR_FIND %q is not in %s', find, fname))
  end
  local function position(offset) -- 1-based byte offset into text -> 0-based row, col
    local before = text:sub(1, offset - 1)
    local row = select(2, before:gsub('\n', ''))
    local line_start = before:match('.*\n()') or 1
    return row, offset - line_start
  end
  local start_row, start_col = position(at)
  local end_row, end_col = position(at + #find)
  local seen_before = #published
  vim.api.nvim_buf_set_text(bufnr, start_row, start_col, end_row, end_col, vim.split(replace, '\n', { plain = true }))
  step(string.format('replaced %q by %q at %d:%d (in the buffer only)', find, replace, start_row + 1, start_col + 1))

  local function with_code(entry)
    for _, d in ipairs(entry and entry.diagnostics or {}) do
      if tostring(d.code) == code then
        return d
      end
    end
    return nil
  end
  local diagnostic
  wait_for(timeout, 'a diagnostic ' .. code .. ' after the edit', function()
    local entry, index = latest()
    if index > seen_before and with_code(entry) then
      diagnostic = with_code(entry)
      return true
    end
    return false
  end)
  step(string.format('diagnostic %s at %d:%d: %s', code, diagnostic.range.start.line + 1,
    diagnostic.range.start.character + 1, tostring(diagnostic.message):gsub('\n', ' ')))

  -- 3. The quick fix.
  local params = {
    textDocument = { uri = vim.uri_from_bufnr(bufnr) },
    range = diagnostic.range,
    context = { diagnostics = { diagnostic } },
  }
  local actions, err = first_answer(vim.lsp.buf_request_sync(bufnr, 'textDocument/codeAction', params, timeout))
  if err then
    fail('textDocument/codeAction failed: ' .. vim.inspect(err))
  end
  if type(actions) ~= 'table' or #actions == 0 then
    fail('textDocument/codeAction returned no action: ' .. vim.inspect(actions))
  end
  local action
  for _, candidate in ipairs(actions) do
    if type(candidate.kind) == 'string' and (candidate.kind == 'quickfix' or candidate.kind:sub(1, 9) == 'quickfix.') then
      action = candidate
      break
    end
  end
  if not action then
    local titles = {}
    for _, candidate in ipairs(actions) do
      table.insert(titles, string.format('%q (kind %s)', tostring(candidate.title), tostring(candidate.kind)))
    end
    fail('no code action of kind quickfix among: ' .. table.concat(titles, ', '))
  end
  step(string.format('%d code actions; the first quick fix: %q', #actions, tostring(action.title)))
  if action.edit == nil then
    local capabilities = client.server_capabilities or {}
    local provider = capabilities.codeActionProvider
    if type(provider) == 'table' and provider.resolveProvider then
      local resolved, resolve_err = first_answer(vim.lsp.buf_request_sync(bufnr, 'codeAction/resolve', action, timeout))
      if resolve_err then
        fail('codeAction/resolve failed: ' .. vim.inspect(resolve_err))
      end
      action = resolved or action
      step('resolved the code action')
    end
  end
  if action.edit == nil then
    fail('the quick fix has no WorkspaceEdit: ' .. vim.inspect(action))
  end
  local seen_fix = #published
  vim.lsp.util.apply_workspace_edit(action.edit, client.offset_encoding or 'utf-16')
  step('applied its WorkspaceEdit')

  -- 4. The mistake is gone.
  local now = table.concat(vim.api.nvim_buf_get_lines(bufnr, 0, -1, false), '\n')
  if not now:find(find, 1, true) then
    fail(string.format('after the quick fix the buffer does not hold %q again', find))
  end
  wait_for(timeout, 'diagnostics without ' .. code .. ' after the fix', function()
    local entry, index = latest()
    return index > seen_fix and with_code(entry) == nil
  end)
  local last = latest()
  step(string.format('diagnostics after the fix: %d, none %s; the buffer %s the original text', #last.diagnostics, code,
    now == text and 'is again' or 'differs from'))

  vim.lsp.stop_client(client.id)
  vim.wait(2000, function()
    return exited ~= nil
  end, 20)
  say('nvim_roundtrip: OK')
end

local ok, message = xpcall(main, debug.traceback)
if not ok then
  if not failed then
    say('FAIL: ' .. tostring(message))
    pcall(dump_state)
    quit_failure()
  end
else
  vim.cmd('qa!')
end
