-- LightRocks for Neovim 0.7 or newer: the six model languages as filetypes, and the language
-- server `lightrocks lsp` (LSP 3.17 over stdio) started on them. See docs/editors.md.
--
-- Use it by copying this file to ~/.config/nvim/lua/lightrocks.lua and putting into init.lua
--
--   require('lightrocks').setup()
--
-- or, without copying, with the path of your checkout:
--
--   dofile('/path/to/lightrocks/editors/nvim/lightrocks.lua').setup()
--
-- setup() takes a table of options, all optional:
--
--   cmd       = { '/path/to/lightrocks', 'lsp' }   -- the server (default { 'lightrocks', 'lsp' })
--   workcell  = 'models/cells/ScrewCell.workcell'  -- initializationOptions.workcell; relative to
--                                                  -- the root folder (default '': none)
--   keymaps   = true                               -- the buffer-local keymaps below (default false)
--   on_attach = function(client, bufnr) ... end    -- called when the server attaches to a buffer
--   config    = { ... }                            -- more fields for the client configuration
--                                                  -- (handlers, capabilities, on_exit, ...)
--
-- The root folder of a model is the nearest folder above it that holds a lightrocks.toml, else
-- the nearest one that holds .git, else the model's own folder. One server runs per root.

local M = {}

-- File extension -> filetype. The filetypes are the language ids of the VS Code extension,
-- and nvim sends the filetype as the LSP languageId.
M.filetypes = {
  cd = 'lightrocks-cd',
  action = 'lightrocks-action',
  skill = 'lightrocks-skill',
  task = 'lightrocks-task',
  process = 'lightrocks-process',
  workcell = 'lightrocks-workcell',
}

M.options = {
  cmd = { 'lightrocks', 'lsp' },
  workcell = '',
  keymaps = false,
}

local uv = vim.loop

local function exists(path)
  return uv.fs_stat(path) ~= nil
end

local function parent(dir)
  local up = vim.fn.fnamemodify(dir, ':h')
  if up == dir then
    return nil
  end
  return up
end

local function find_upward(dir, marker)
  while dir do
    if exists(dir .. '/' .. marker) then
      return dir
    end
    dir = parent(dir)
  end
  return nil
end

--- The root folder for the file `path` (lightrocks.toml, else .git, else its folder).
function M.root_dir(path)
  local dir
  if path == nil or path == '' then
    dir = vim.fn.getcwd()
  else
    dir = vim.fn.fnamemodify(path, ':p:h')
  end
  return find_upward(dir, 'lightrocks.toml') or find_upward(dir, '.git') or dir
end

local function workcell_for(root)
  local workcell = M.options.workcell or ''
  if workcell ~= '' then
    workcell = vim.fn.expand(workcell)
    if workcell:sub(1, 1) ~= '/' and not workcell:match('^%a:[/\\]') then
      workcell = root .. '/' .. workcell
    end
  end
  return workcell
end

-- Optional keymaps, buffer-local, only with setup({ keymaps = true }). Newer Neovims map some
-- of these by themselves (K, grn, gra, grr); these are the same functions.
local function set_keymaps(bufnr)
  local function map(lhs, rhs, desc)
    vim.keymap.set('n', lhs, rhs, { buffer = bufnr, silent = true, desc = desc })
  end
  map('gd', vim.lsp.buf.definition, 'LightRocks: go to definition')
  map('gr', vim.lsp.buf.references, 'LightRocks: references')
  map('K', vim.lsp.buf.hover, 'LightRocks: hover')
  map('<leader>rn', vim.lsp.buf.rename, 'LightRocks: rename')
  map('<leader>ca', vim.lsp.buf.code_action, 'LightRocks: code action')
  map('<leader>f', function()
    if vim.lsp.buf.format then
      vim.lsp.buf.format({ async = true })
    else
      vim.lsp.buf.formatting() -- Neovim 0.7
    end
  end, 'LightRocks: format')
  map('[d', vim.diagnostic.goto_prev, 'previous diagnostic')
  map(']d', vim.diagnostic.goto_next, 'next diagnostic')
end

-- Neovim 0.7 has no vim.lsp.start: one client per root folder, attached to each buffer.
local clients_by_root = {}

--- The client configuration for a buffer whose root folder is `root`.
function M.client_config(root)
  local config = {
    name = 'lightrocks',
    cmd = M.options.cmd,
    root_dir = root,
    workspace_folders = { { uri = vim.uri_from_fname(root), name = vim.fn.fnamemodify(root, ':t') } },
    init_options = { workcell = workcell_for(root) },
    flags = { debounce_text_changes = 150 },
    on_attach = function(client, bufnr)
      if M.options.keymaps then
        set_keymaps(bufnr)
      end
      if M.options.on_attach then
        M.options.on_attach(client, bufnr)
      end
    end,
  }
  for key, value in pairs(M.options.config or {}) do
    config[key] = value
  end
  return config
end

--- Starts the server for the buffer `bufnr` (or attaches it to the one of its root folder).
--- Returns the client id.
function M.start(bufnr)
  if bufnr == nil or bufnr == 0 then
    bufnr = vim.api.nvim_get_current_buf()
  end
  local root = M.root_dir(vim.api.nvim_buf_get_name(bufnr))
  local config = M.client_config(root)
  if vim.lsp.start then
    local id
    vim.api.nvim_buf_call(bufnr, function()
      id = vim.lsp.start(config)
    end)
    return id
  end
  local id = clients_by_root[root]
  local client = id and vim.lsp.get_client_by_id(id)
  if not client or client.is_stopped() then
    id = vim.lsp.start_client(config)
    clients_by_root[root] = id
  end
  if id then
    vim.lsp.buf_attach_client(bufnr, id)
  end
  return id
end

--- Sets the filetypes and starts the server on them. `options` as at the top of this file.
function M.setup(options)
  M.options = vim.tbl_extend('force', M.options, options or {})
  local patterns, filetypes = {}, {}
  for extension, filetype in pairs(M.filetypes) do
    table.insert(patterns, '*.' .. extension)
    table.insert(filetypes, filetype)
  end
  if vim.filetype and vim.filetype.add and vim.fn.has('nvim-0.8') == 1 then
    vim.filetype.add({ extension = M.filetypes })
  end
  local group = vim.api.nvim_create_augroup('lightrocks', { clear = true })
  -- Also without filetype detection (`nvim -u NONE`) and on Neovim 0.7, where `*.action` and
  -- `*.task` are other filetypes (privoxy, taskedit).
  vim.api.nvim_create_autocmd({ 'BufRead', 'BufNewFile' }, {
    group = group,
    pattern = patterns,
    callback = function(args)
      local filetype = M.filetypes[vim.fn.fnamemodify(args.file, ':e')]
      if filetype and vim.bo[args.buf].filetype ~= filetype then
        vim.bo[args.buf].filetype = filetype
      end
    end,
  })
  vim.api.nvim_create_autocmd('FileType', {
    group = group,
    pattern = filetypes,
    callback = function(args)
      vim.bo[args.buf].commentstring = '// %s'
      M.start(args.buf)
    end,
  })
  vim.api.nvim_create_user_command('LightRocksVerify', M.verify, {
    desc = 'LightRocks: verify the model of this buffer; the findings go to the quickfix list',
  })
  return M
end

--- :LightRocksVerify: `workspace/executeCommand` lightrocks.verify on the current buffer; the
--- summary is echoed and the findings are put into the quickfix list.
function M.verify()
  local bufnr = vim.api.nvim_get_current_buf()
  local uri = vim.uri_from_bufnr(bufnr)
  local params = { command = 'lightrocks.verify', arguments = { uri } }
  vim.lsp.buf_request(bufnr, 'workspace/executeCommand', params, function(err, result)
    if err then
      vim.notify('LightRocks: verification failed: ' .. (err.message or vim.inspect(err)), vim.log.levels.ERROR)
      return
    end
    if type(result) ~= 'table' then
      vim.notify('LightRocks: the server sent no verification result', vim.log.levels.WARN)
      return
    end
    local names = { 'error', 'warning', 'note', 'note' }
    local items = {}
    for _, finding in ipairs(result.findings or {}) do
      local start = (finding.range or {}).start or { line = 0, character = 0 }
      table.insert(items, {
        filename = finding.uri and vim.uri_to_fname(finding.uri) or nil,
        lnum = start.line + 1,
        col = start.character + 1,
        type = (type(finding.severity) == 'number' and names[finding.severity] or tostring(finding.severity or 'error')):sub(1, 1):upper(),
        text = string.format('[%s] %s', tostring(finding.code or ''), finding.message or ''),
      })
    end
    vim.fn.setqflist({}, ' ', { title = 'LightRocks verify', items = items })
    vim.notify('LightRocks: ' .. (result.summary or (#items .. ' findings')))
    if #items > 0 then
      vim.cmd('copen')
    end
  end)
end

return M
