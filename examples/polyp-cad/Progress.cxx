/*=========================================================================
 *
 *  LinesOfCurvature: lines of curvature for polyp detection in CT colonography.
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *=========================================================================*/
#include "Progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace polypcad {

ProgressBar::ProgressBar(std::string task, bool quiet)
    : m_Task(std::move(task))
    , m_Quiet(quiet)
    , m_Terminal(::isatty(2) != 0)
{}

ProgressBar::~ProgressBar()
{
  if (m_Terminal && !m_Quiet && m_LastPercent >= 0 && !m_Finished)
  {
    std::fputc('\n', stderr);
  }
}

void
ProgressBar::Update(const std::string & stage, double fraction)
{
  if (m_Quiet)
  {
    return;
  }
  const int percent = static_cast<int>(std::min(1.0, std::max(0.0, fraction)) * 100.0);
  if (m_Terminal)
  {
    if (percent == m_LastPercent && stage == m_Stage)
    {
      return;
    }
    constexpr int width = 30;
    const int     filled = percent * width / 100;
    std::fprintf(stderr,
                 "\r%s [%.*s%*s] %3d%% %-12s",
                 m_Task.c_str(),
                 filled,
                 "##############################",
                 width - filled,
                 "",
                 percent,
                 stage.c_str());
    std::fflush(stderr);
  }
  else if (stage != m_Stage || percent / 10 != m_LastPercent / 10)
  {
    std::fprintf(stderr, "%s: %s %d%%\n", m_Task.c_str(), stage.c_str(), percent);
  }
  m_Stage = stage;
  m_LastPercent = percent;
}

void
ProgressBar::Finish()
{
  if (m_Terminal && !m_Quiet && m_LastPercent >= 0 && !m_Finished)
  {
    std::fputc('\n', stderr);
  }
  m_Finished = true;
}

} // namespace polypcad
