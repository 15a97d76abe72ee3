-- Orthanc Lua script: computer-aided polyp detection on every CT colonography study that becomes stable.
--
-- When a study has received no new instance for StableAge seconds, Orthanc calls OnStableStudy.  The script
--   1. skips the study when it already carries polyp-cad's reports (an SR series whose Manufacturer is
--      "LinesOfCurvature" or whose Series Description starts with "polyp-cad"): a study is processed once;
--   2. takes the study's CT series with the most instances (a study without CT is reported and left alone);
--   3. writes its instances into a temporary folder (from Orthanc's own storage, through the built-in REST API:
--      no network), runs `polyp-cad detect --sr` on it, and
--   4. stores the two structured reports (colon-cad-sr.dcm, measurement-report.dcm) back into Orthanc, where they
--      join the same study (same Study Instance UID and patient).
-- Any failure is one line in Orthanc's log ("polyp-cad: ...") and nothing is stored: the reports are sent only
-- after detect has succeeded and both exist, and a first report already stored is deleted again if the second
-- cannot be.  The temporary folder is removed in every case.
--
-- Settings: the "PolypCad" section of Orthanc's configuration (examples/orthanc/start.sh writes it):
--   "Program"    the polyp-cad program (default "polyp-cad", found on PATH)
--   "WorkFolder" where the temporary folders go (default "/tmp")
--   "Options"    further detect options, e.g. "--operating-point fp=2" (default none)

local REPORTS = { 'colon-cad-sr.dcm', 'measurement-report.dcm' }

local function Settings()
  local config = GetOrthancConfiguration() or {}
  local cad = config['PolypCad'] or {}
  return {
    program = cad['Program'] or 'polyp-cad',
    work = cad['WorkFolder'] or '/tmp',
    options = cad['Options'] or '',
  }
end

local function Quote(text)
  return "'" .. string.gsub(text, "'", "'\\''") .. "'"
end

local function Say(study, message)
  -- One line, whatever the message holds.
  print('polyp-cad: study ' .. study .. ': ' .. string.gsub(message, '[\r\n]+', ' '))
end

local function Succeeded(a, b, c)
  -- os.execute: Lua 5.1 returns the status code, 5.2 and later true / nil, 'exit', code.
  return a == true or a == 0
end

local function ReadFile(path)
  local file = io.open(path, 'rb')
  if file == nil then
    return nil
  end
  local content = file:read('a')
  file:close()
  return content
end

local function WriteFile(path, content)
  local file = io.open(path, 'wb')
  if file == nil then
    return false
  end
  local ok = file:write(content)
  file:close()
  return ok ~= nil
end

local function LastLine(path)
  local text = ReadFile(path) or ''
  local last = ''
  for line in string.gmatch(text, '[^\r\n]+') do
    last = line
  end
  return last
end

local function Describe(series)
  local tags = series['MainDicomTags'] or {}
  return tags['Modality'] or '', tags['SeriesDescription'] or '', tags['Manufacturer'] or ''
end

local function Process(studyId, studyUid)
  local settings = Settings()
  local series = ParseJson(RestApiGet('/studies/' .. studyId .. '/series'))
  local ct = nil
  for _, s in ipairs(series) do
    local modality, description, manufacturer = Describe(s)
    if modality == 'SR' and (manufacturer == 'LinesOfCurvature' or string.sub(description, 1, 9) == 'polyp-cad') then
      Say(studyUid, 'already carries its reports (series "' .. description .. '"); not processed again')
      return
    end
    if modality == 'CT' and (ct == nil or #s['Instances'] > #ct['Instances']) then
      ct = s
    end
  end
  if ct == nil then
    local found = {}
    for _, s in ipairs(series) do
      local modality = Describe(s)
      table.insert(found, modality ~= '' and modality or '?')
    end
    Say(studyUid, 'no CT series (' .. table.concat(found, ', ') .. '); nothing stored')
    return
  end

  local pipe = io.popen('mktemp -d ' .. Quote(settings.work .. '/polyp-cad-orthanc.XXXXXX'))
  local work = pipe and pipe:read('l') or nil
  if pipe then
    pipe:close()
  end
  if work == nil or work == '' then
    Say(studyUid, 'cannot make a temporary folder in ' .. settings.work .. '; nothing stored')
    return
  end
  local ok, message = pcall(function()
    os.execute('mkdir ' .. Quote(work .. '/dicom'))
    for n, instance in ipairs(ct['Instances']) do
      local content = RestApiGet('/instances/' .. instance .. '/file')
      if content == nil or not WriteFile(string.format('%s/dicom/%06d.dcm', work, n), content) then
        error('cannot copy instance ' .. instance .. ' into ' .. work, 0)
      end
    end
    local command = Quote(settings.program) .. ' detect --dicom ' .. Quote(work .. '/dicom') .. ' --out ' ..
                    Quote(work .. '/result') .. ' --sr --quiet --render none ' .. settings.options .. ' > ' ..
                    Quote(work .. '/detect.log') .. ' 2>&1'
    if not Succeeded(os.execute(command)) then
      error('detect failed: ' .. LastLine(work .. '/detect.log'), 0)
    end
    local contents = {}
    for _, name in ipairs(REPORTS) do
      contents[name] = ReadFile(work .. '/result/' .. name)
      if contents[name] == nil then
        error('detect wrote no ' .. name, 0)
      end
    end
    local stored = {}
    for _, name in ipairs(REPORTS) do
      local posted, answer = pcall(RestApiPost, '/instances', contents[name])
      local id = posted and answer and ParseJson(answer)['ID'] or nil
      if id == nil then
        for _, earlier in ipairs(stored) do
          pcall(RestApiDelete, '/instances/' .. earlier)
        end
        error('Orthanc refused ' .. name .. ' (' .. tostring(answer) .. ')', 0)
      end
      table.insert(stored, id)
    end
    local marks = ParseJson(ReadFile(work .. '/result/marks.json') or '{"marks": []}')['marks'] or {}
    Say(studyUid, 'stored ' .. #REPORTS .. ' reports with ' .. #marks .. ' mark(s) on series ' ..
                  ((ct['MainDicomTags'] or {})['SeriesInstanceUID'] or ct['ID']))
  end)
  os.execute('rm -rf ' .. Quote(work))
  if not ok then
    Say(studyUid, tostring(message) .. '; nothing stored')
  end
end

function OnStableStudy(studyId, tags, metadata)
  local studyUid = (tags and tags['StudyInstanceUID']) or studyId
  local ok, message = pcall(Process, studyId, studyUid)
  if not ok then
    Say(studyUid, 'failed: ' .. tostring(message) .. '; nothing stored')
  end
end
