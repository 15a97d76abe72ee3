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
#ifndef PolypCadProgress_h
#define PolypCadProgress_h

#include <string>

namespace polypcad {

/** Progress on standard error: a bar redrawn in place on a terminal, plain lines otherwise (a line per
 * stage and per 10 %), nothing with quiet. */
class ProgressBar
{
public:
  explicit ProgressBar(std::string task, bool quiet = false);
  ~ProgressBar();
  void
  Update(const std::string & stage, double fraction);
  void
  Finish();

private:
  std::string m_Task;
  bool        m_Quiet;
  bool        m_Terminal;
  std::string m_Stage;
  int         m_LastPercent{ -1 };
  bool        m_Finished{ false };
};

} // namespace polypcad

#endif
